# Fails when the link command of a test binary names Ceres or PCL: the binary links one
# library of ours (emvlio_io or emvlio_sim) and the whole transitive link line is in LINK_TXT
# (the Makefile generator's link.txt). The runtime /proc/self/maps tests cannot see this:
# --as-needed drops a library whose symbols are unused, even if the target links it.
if(NOT EXISTS "${LINK_TXT}")
  message(STATUS "no ${LINK_TXT} (not the Makefile generator): nothing to check")
  return()
endif()
file(READ "${LINK_TXT}" line)
if(line MATCHES "(libceres[^ ]*|libpcl_[^ ]*|-lceres|-lpcl)")
  message(FATAL_ERROR "${TARGET} links ${CMAKE_MATCH_1}: ${line}")
endif()
message(STATUS "${TARGET}: no Ceres, no PCL on its link line")

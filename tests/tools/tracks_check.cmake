# emvlio tracks on the real EuRoC sample (../shared/data/real/euroc_v1_01_micro): a 752 x 480
# RGB PNG, the same bytes from a second run (deterministic); an unknown camera and a frame past
# the end exit 2 (usage) and 1 naming what is wrong. Exits 77 (skipped) when the real data is absent.
set(euroc "${REAL}/euroc_v1_01_micro")
if(NOT EXISTS "${euroc}/mav0/imu0/data.csv")
  message("no real data at ${euroc}: skipped")
  cmake_language(EXIT 77)
endif()

function(tracks out expect_rc expect_text)
  execute_process(COMMAND ${CMD} tracks --input ${euroc} ${ARGN} --out ${out}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(NOT rc EQUAL expect_rc)
    message(FATAL_ERROR "tracks ${ARGN}: exit ${rc}, expected ${expect_rc}: ${o}${e}")
  endif()
  string(FIND "${o}${e}" "${expect_text}" at)
  if(at LESS 0)
    message(FATAL_ERROR "tracks ${ARGN}: '${expect_text}' not in: ${o}${e}")
  endif()
endfunction()

tracks(${OUT}/tracks_a.png 0 "frame set 40" --camera cam1 --frame 40)
tracks(${OUT}/tracks_b.png 0 "frame set 40" --camera cam1 --frame 40)
file(READ ${OUT}/tracks_a.png head HEX LIMIT 26)
# PNG signature, IHDR: width 0x2f0 = 752, height 0x1e0 = 480, 8 bits, colour type 2 (RGB).
if(NOT head MATCHES "^89504e470d0a1a0a0000000d49484452000002f0000001e00802")
  message(FATAL_ERROR "not a 752x480 RGB PNG: ${head}")
endif()
file(SHA256 ${OUT}/tracks_a.png a)
file(SHA256 ${OUT}/tracks_b.png b)
if(NOT a STREQUAL b)
  message(FATAL_ERROR "two runs gave different bytes")
endif()
tracks(${OUT}/tracks_c.png 2 "no camera 'cam9'" --camera cam9)
tracks(${OUT}/tracks_d.png 1 "ends after" --frame 500)

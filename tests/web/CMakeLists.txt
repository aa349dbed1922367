# The status page in headless Chromium (label web; skips when chromium is absent).
emvlio_add_test(web_status_page_test SOURCES status_page_test.cpp
  LIBS emvlio_server PkgConfig::HTTPLIB LABELS web TIMEOUT 180)
# The same page on real jobs of the shipped estimator (ci_quad, quad_hard held at 20 s).
emvlio_add_test(web_estimator_pages_test SOURCES estimator_pages_test.cpp
  LIBS emvlio_server_estimator PkgConfig::HTTPLIB LABELS web TIMEOUT 900)

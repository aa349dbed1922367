#!/usr/bin/env bash
# Enforces the dependency rule of docs/ARCHITECTURE.md by grepping includes:
#   estimator/  includes only estimator/ (and third-party headers); vision/ and lidar/ are
#               siblings: vision includes no lidar/, map/ or registration/, lidar no vision/
#               (the camera models, estimator/vision/camera_model.*, include no OpenCV);
#               io/ reaches neither odometry/ nor eval/; eval/ uses common/ only
#   render/     includes only render/
#   sim/        may include estimator/ (not odometry/) and render/, not runner/, server/, tools/
#   runner/     the run layer: estimator/, sim/, render/; not server/ or tools/
#   server/     anything but tools/
# Heavy GL headers stay out of public headers (OSMesa behind a pimpl).
set -uo pipefail
cd "$(dirname "$0")/.."
fail=0
check() {  # folder, forbidden-include regex, description
  local hits
  hits=$(grep -rnE "#include *\"($2)/" "$1" --include='*.hpp' --include='*.cpp' --include='*.h' 2>/dev/null)
  if [[ -n "$hits" ]]; then
    echo "layering: $1 must not include $3:"; echo "$hits"; fail=1
  fi
}
check estimator 'render|sim|runner|server|tools' 'render/, sim/, runner/, server/ or tools/'
check estimator/io 'estimator/odometry|estimator/eval' 'estimator/odometry/ or estimator/eval/ (io is below both)'
check estimator/eval 'estimator/(imu|lidar|map|registration|vision|backend|odometry|io)' 'anything of the estimator but common/'
check estimator/vision 'estimator/lidar|estimator/map|estimator/registration' 'estimator/lidar/, map/ or registration/'
check estimator/lidar 'estimator/vision' 'estimator/vision/'
check render 'estimator|sim|server|tools' 'estimator/, sim/, server/ or tools/'
check sim 'estimator/odometry|runner|server|tools' 'estimator/odometry/, runner/, server/ or tools/'
check runner 'server|tools' 'server/ or tools/'
check server 'tools' 'tools/'
# The camera models are Eigen only (the visual front end may bring OpenCV into vision/ later).
cv=$(grep -lE '#include *<opencv' estimator/vision/camera_model.* 2>/dev/null)
if [[ -n "$cv" ]]; then echo "layering: OpenCV in the camera models:"; echo "$cv"; fail=1; fi
gl=$(grep -rlE '#include *<(GL/osmesa|GL/gl|GL/glext)\.h>' --include='*.hpp' --include='*.h' estimator render sim server tools 2>/dev/null)
if [[ -n "$gl" ]]; then echo "layering: GL headers in public headers:"; echo "$gl"; fail=1; fi
if [[ $fail -eq 0 ]]; then echo "layering: ok"; fi
exit $fail

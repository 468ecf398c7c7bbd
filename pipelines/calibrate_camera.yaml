# Intrinsic calibration from chessboard images (seed 6.2: the camera is
# calibrated before the experiments). Defaults: OpenCV's sample boards.
#   visatec run pipelines/calibrate_camera.yaml [--set images='my/*.png'] [--set output=camera.yaml]
graph: calibrate_camera
description: Chessboard images -> calib.Camera -> OpenCV calibration YAML
params:
  images: /usr/share/doc/opencv-doc/examples/data/left[0-9]*.jpg
  output: ../build/output/camera.yaml
  board_cols: 9
  board_rows: 6
  square_size: 0.025
nodes:
  read:
    type: image.Read
    params: {path: "${images}", grayscale: true}
  calibrate:
    type: calib.Camera
    params:
      board_cols: "${board_cols}"
      board_rows: "${board_rows}"
      square_size: "${square_size}"
      path: "${output}"
    inputs: {image: read.image}

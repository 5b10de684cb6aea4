# Failure case: the camera looks at the floor beside the table, so it sees no marker.
# Everything else is the default pizza scene.
extends: pizza_ball.yaml

camera:
  pose: { position: [1.6, 0.9, 0.9], rpy: [3.14159265, 0.0, 0.0] }

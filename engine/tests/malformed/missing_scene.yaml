# A scene path that does not exist: paths are relative to the tree file's folder.
scene: scenes/pizza_ball.yaml
tree: always_success

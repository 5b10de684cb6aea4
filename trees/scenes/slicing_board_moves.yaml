# The cucumber slicing scene, with the board sliding 3 cm along world y while the knife is in
# the item (t = 40 s).
extends: slicing_cucumber.yaml

disturbances:
  - { at: 40.0, move_board: [0.0, 0.03, 0.0], duration: 0.5 }

# Slicing parameters per material: the x amplitude of the sawing stroke and the downward
# height of one slicing action, read by the `slice` node's `material` port and written by
# `probe_material` after it classifies an item. Edit freely: the file is checked when it is
# loaded (unknown fields, missing values, negative or out-of-range numbers are errors with
# file:line:column).
#
# Source of every row below: seed 001 (multimodal slicing pipeline), Table 6.1 "Food items and
# their DMP parameters", amplitude and height in cm, found "manually from human trial and
# error" (§4); stored here in metres. "Old" items had been in the refrigerator for over a
# week. Items the paper could not cut carry `not_sliceable` with the reason instead of
# numbers (§6.4.2: "hard objects that were unable to be cut").
#
# Each entry:  amplitude: m in [0, 0.3)   height: m in (0, 0.15)   source: text
#         or:  not_sliceable: reason      source: text
materials:
  apple: { amplitude: 0.055, height: 0.02, source: "seed 001 Table 6.1, row 'Apple': 5.5 cm / 2 cm" }
  banana: { amplitude: 0.042, height: 0.02, source: "seed 001 Table 6.1, row 'Banana': 4.2 cm / 2 cm" }
  bell_pepper: { amplitude: 0.055, height: 0.02, source: "seed 001 Table 6.1, row 'Bell Pepper': 5.5 cm / 2 cm" }
  bread: { amplitude: 0.08, height: 0.01, source: "seed 001 Table 6.1, row 'Bread': 8 cm / 1 cm" }
  broccoli: { amplitude: 0.07, height: 0.02, source: "seed 001 Table 6.1, row 'Broccoli': 7 cm / 2 cm" }
  corn:
    not_sliceable: "seed 001 could not cut corn (Table 6.1: Not Possible)"
    source: "seed 001 Table 6.1, row 'Corn': Not Possible / Not Possible"
  cucumber: { amplitude: 0.069, height: 0.04, source: "seed 001 Table 6.1, row 'Cucumber': 6.9 cm / 4 cm" }
  frozen_lemon: { amplitude: 0.06, height: 0.015, source: "seed 001 Table 6.1, row 'Frozen Lemon': 6 cm / 1.5 cm" }
  kiwi: { amplitude: 0.042, height: 0.02, source: "seed 001 Table 6.1, row 'Kiwi': 4.2 cm / 2 cm" }
  lemon: { amplitude: 0.06, height: 0.025, source: "seed 001 Table 6.1, row 'Lemon': 6 cm / 2.5 cm" }
  old_banana: { amplitude: 0.042, height: 0.015, source: "seed 001 Table 6.1, row 'Old Banana': 4.2 cm / 1.5 cm" }
  old_carrot: { amplitude: 0.033, height: 0.02, source: "seed 001 Table 6.1, row 'Old Carrot': 3.3 cm / 2 cm" }
  old_celery: { amplitude: 0.06, height: 0.02, source: "seed 001 Table 6.1, row 'Old Celery': 6 cm / 2 cm" }
  old_cheese: { amplitude: 0.06, height: 0.03, source: "seed 001 Table 6.1, row 'Old Cheese': 6 cm / 3 cm" }
  old_cucumber: { amplitude: 0.069, height: 0.02, source: "seed 001 Table 6.1, row 'Old Cucumber': 6.9 cm / 2 cm" }
  old_tomato: { amplitude: 0.06, height: 0.015, source: "seed 001 Table 6.1, row 'Old Tomato': 6 cm / 1.5 cm" }
  old_watermelon: { amplitude: 0.07, height: 0.015, source: "seed 001 Table 6.1, row 'Old Watermelon': 7 cm / 1.5 cm" }
  onion: { amplitude: 0.05, height: 0.02, source: "seed 001 Table 6.1, row 'Onion': 5 cm / 2 cm" }
  orange: { amplitude: 0.05, height: 0.02, source: "seed 001 Table 6.1, row 'Orange': 5 cm / 2 cm" }
  portobello_mushroom: { amplitude: 0.08, height: 0.0075, source: "seed 001 Table 6.1, row 'Portobello Mushroom': 8 cm / 0.75 cm" }
  potato: { amplitude: 0.06, height: 0.03, source: "seed 001 Table 6.1, row 'Potato': 6 cm / 3 cm" }
  spaghetti_squash:
    not_sliceable: "seed 001 could not cut spaghetti squash (Table 6.1: Not Possible)"
    source: "seed 001 Table 6.1, row 'Spaghetti Squash': Not Possible / Not Possible"
  tofu: { amplitude: 0.0, height: 0.05, source: "seed 001 Table 6.1, row 'Tofu': 0 cm / 5 cm" }
  tomato: { amplitude: 0.064, height: 0.025, source: "seed 001 Table 6.1, row 'Tomato': 6.4 cm / 2.5 cm" }
  zucchini: { amplitude: 0.05, height: 0.025, source: "seed 001 Table 6.1, row 'Zucchini': 5 cm / 2.5 cm" }

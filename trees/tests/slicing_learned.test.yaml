# Tree tests of the learned-policy slicing mission: the policy is the one learned for the
# probed material's firmness, each cut presses until the knife is on the board, a press
# that does not get there takes the cut again, and a material with no reference hardness is a
# fault that stops the mission before any cut. Vision, the probe and the knife are mocked;
# `lookup_policy` reads the shipped table.
tree: ../slicing_learned.yaml
cases:
  - name: every cut is pressed with the policy learned for the item's firmness, then drawn along the board
    mocks:
      approach: success
      retract: success
      recover: success
      find_board: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      find_item: { status: success, set: { item: { centre: [0.45, 0.0, 0.04], axis: [0.0, 1.0, 0.0], length: 0.2, width: 0.04 } } }
      plan: { status: success, set: { cuts: [ { position: [0.0, -0.09, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] }, { position: [0.0, -0.08, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } ], count: 2, probe: { position: [0.0, 0.05, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } } }
      # cucumber: w 31.4 N is firmness level 7
      press: { status: success, set: { amplitude: 0.069, height: 0.04, reference_hardness: 31.416 } }
      board_now: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      board_again: failure
      touch: success
      press_through: [running, running, success]
      last_draw: [running, success]
    expect:
      status: success
      ticked: { policy: 1, above_cut: 2, touch: 2, press_through: 4, last_draw: 3, cut_done: 2, recover_stop: 0, park_last: 1 }
      blackboard:
        firmness: 7
        theta: [0.061036507457940176, 0.7158926594979138, 0.09982254378047789, 0.2705547610380587]
        cuts: []
      trace: ["press_through: success", "last_draw: success", "cut_done: success", "press_through: success", "park_last: success"]

  - name: a press that does not reach the board (it rose, or ran out of time) lifts and takes the same cut again
    mocks:
      approach: success
      retract: success
      recover: success
      find_board: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      find_item: { status: success, set: { item: { centre: [0.45, 0.0, 0.04], axis: [0.0, 1.0, 0.0], length: 0.2, width: 0.04 } } }
      plan: { status: success, set: { cuts: [ { position: [0.0, -0.09, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] }, { position: [0.0, -0.08, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } ], count: 2, probe: { position: [0.0, 0.05, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } } }
      press: { status: success, set: { amplitude: 0.069, height: 0.04, reference_hardness: 9.74 } }
      board_now: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      board_again: failure
      touch: success
      press_through: [failure, success]
      last_draw: success
    expect:
      status: success
      ticked: { above_cut: 3, press_through: 3, last_draw: 2, cut_done: 2, recover_stop: 1, lift_after_failure: 1 }
      blackboard: { firmness: 5 }

  - name: a press that keeps missing the board fails the mission after three attempts, the knife lifted
    mocks:
      approach: success
      retract: success
      recover: success
      find_board: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      find_item: { status: success, set: { item: { centre: [0.45, 0.0, 0.04], axis: [0.0, 1.0, 0.0], length: 0.2, width: 0.04 } } }
      plan: { status: success, set: { cuts: [ { position: [0.0, -0.09, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } ], count: 1, probe: { position: [0.0, 0.05, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } } }
      press: { status: success, set: { amplitude: 0.069, height: 0.04, reference_hardness: 31.416 } }
      board_now: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      board_again: failure
      touch: success
      press_through: failure
      last_draw: success
    expect:
      status: failure
      ticked: { press_through: 3, last_draw: 0, recover_stop: 3, lift_after_failure: 3, park_last: 0 }

  - name: a material whose reference hardness is unknown stops the mission before any cut
    mocks:
      approach: success
      retract: success
      recover: success
      find_board: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      find_item: { status: success, set: { item: { centre: [0.45, 0.0, 0.04], axis: [0.0, 1.0, 0.0], length: 0.2, width: 0.04 } } }
      plan: { status: success, set: { cuts: [ { position: [0.0, -0.09, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } ], count: 1, probe: { position: [0.0, 0.05, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } } }
      press: { status: success, set: { amplitude: 0.069, height: 0.04 } }
      board_now: success
      board_again: failure
      touch: success
      press_through: success
      last_draw: success
    expect:
      status: failure
      ticked: { policy: 1, above_cut: 0, press_through: 0 }

# Tree tests of the slicing mission: its decisions with vision, the probe, the knife and the
# event monitor mocked.
tree: ../slicing.yaml
cases:
  - name: each cut saws until the monitor says through, then the next cut is taken from the plan
    mocks:
      approach: success
      retract: success
      recover: success
      find_board: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      find_item: { status: success, set: { item: { centre: [0.45, 0.0, 0.04], axis: [0.0, 1.0, 0.0], length: 0.2, width: 0.04 } } }
      plan: { status: success, set: { cuts: [ { position: [0.0, -0.09, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] }, { position: [0.0, -0.08, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } ], count: 2, probe: { position: [0.0, 0.05, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } } }
      press: { status: success, set: { amplitude: 0.069, height: 0.04 } }
      board_now: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      board_again: failure
      board_slid: failure
      monitor: running
      touch: success
      slipping: failure
      last_draw: success
      stroke: running
      on_board: success
      through: [failure, success, failure, success]
    expect:
      status: success
      ticked: { next_cut: 2, above_cut: 2, stroke: 2, last_draw: 2, cut_done: 2, recover_stop: 0, park_last: 1 }
      halted: [stroke, monitor]
      blackboard: { cuts: [], amplitude: 0.069 }

  - name: a board that slides during a cut stops that attempt, and the cut is taken again where the board is now
    mocks:
      approach: success
      retract: success
      recover: success
      find_board: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      find_item: { status: success, set: { item: { centre: [0.45, 0.0, 0.04], axis: [0.0, 1.0, 0.0], length: 0.2, width: 0.04 } } }
      plan: { status: success, set: { cuts: [ { position: [0.0, -0.09, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] }, { position: [0.0, -0.08, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } ], count: 2, probe: { position: [0.0, 0.05, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } } }
      press: { status: success, set: { amplitude: 0.069, height: 0.04 } }
      board_now: { status: success, set: { pose: { position: [0.45, 0.03, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      board_again: failure
      # The watcher sees the board slide on its second tick, while the first cut saws on.
      watch_board: [running, failure, running]
      monitor: running
      touch: success
      slipping: failure
      last_draw: success
      stroke: running
      on_board: success
      through: [failure, failure, failure, success, failure, success]
    expect:
      status: success
      ticked: { next_cut: 2, cut_done: 2, recover_stop: 1, lift_after_failure: 1, board_now: 3 }
      halted: [stroke, monitor]
      blackboard: { board: { position: [0.45, 0.03, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } }

  - name: a cut not yet through is sawn on before the knife lifts
    mocks:
      approach: success
      retract: success
      recover: success
      find_board: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      find_item: { status: success, set: { item: { centre: [0.45, 0.0, 0.04], axis: [0.0, 1.0, 0.0], length: 0.2, width: 0.04 } } }
      plan: { status: success, set: { cuts: [ { position: [0.0, -0.09, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] }, { position: [0.0, -0.08, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } ], count: 2, probe: { position: [0.0, 0.05, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } } }
      press: { status: success, set: { amplitude: 0.069, height: 0.04 } }
      board_now: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      board_again: failure
      board_slid: failure
      monitor: running
      touch: success
      slipping: failure
      last_draw: success
      stroke: running
      on_board: success
      through: [failure, failure, failure, success, failure, success]
    expect:
      status: success
      ticked: { stroke: 4, cut_done: 2, lift_after_failure: 0 }

  - name: a knife that slips lifts and takes the same cut again
    mocks:
      approach: success
      retract: success
      recover: success
      find_board: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      find_item: { status: success, set: { item: { centre: [0.45, 0.0, 0.04], axis: [0.0, 1.0, 0.0], length: 0.2, width: 0.04 } } }
      plan: { status: success, set: { cuts: [ { position: [0.0, -0.09, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] }, { position: [0.0, -0.08, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } ], count: 2, probe: { position: [0.0, 0.05, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } } }
      press: { status: success, set: { amplitude: 0.069, height: 0.04 } }
      board_now: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      board_again: failure
      board_slid: failure
      monitor: running
      touch: success
      slipping: [success, failure]
      last_draw: success
      stroke: [success, running]
      on_board: success
      through: [failure, success, failure, success]
    expect:
      status: success
      ticked: { next_cut: 2, above_cut: 3, touch: 3, cut_done: 2 }

  - name: a cut still not through after its strokes is taken again, and fails the mission after three attempts
    mocks:
      approach: success
      retract: success
      recover: success
      find_board: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      find_item: { status: success, set: { item: { centre: [0.45, 0.0, 0.04], axis: [0.0, 1.0, 0.0], length: 0.2, width: 0.04 } } }
      plan: { status: success, set: { cuts: [ { position: [0.0, -0.09, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] }, { position: [0.0, -0.08, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } ], count: 2, probe: { position: [0.0, 0.05, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } } }
      press: { status: success, set: { amplitude: 0.069, height: 0.04 } }
      board_now: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      board_again: failure
      board_slid: failure
      monitor: running
      touch: success
      slipping: failure
      last_draw: success
      stroke: success
      on_board: success
      through: failure
    expect:
      status: failure
      ticked: { not_through: 3, recover_stop: 3, lift_after_failure: 3, park_last: 0 }

  - name: a stop that comes back on every attempt (the force limit) fails the mission after three, the knife lifted each time
    mocks:
      approach: success
      retract: success
      recover: success
      find_board: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      find_item: { status: success, set: { item: { centre: [0.45, 0.0, 0.04], axis: [0.0, 1.0, 0.0], length: 0.2, width: 0.04 } } }
      plan: { status: success, set: { cuts: [ { position: [0.0, -0.09, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] }, { position: [0.0, -0.08, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } ], count: 2, probe: { position: [0.0, 0.05, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } } }
      press: { status: success, set: { amplitude: 0.069, height: 0.04 } }
      board_now: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      board_again: failure
      board_slid: failure
      monitor: running
      touch: success
      slipping: failure
      last_draw: success
      stroke: failure
      on_board: success
      through: failure
    expect:
      status: failure
      ticked: { next_cut: 1, stroke: 3, recover_stop: 3, lift_after_failure: 3, cut_done: 0, park_last: 0 }

  - name: a stop once (the arm's reflex) is cleared, the knife lifted and the same cut taken again
    mocks:
      approach: success
      retract: success
      recover: success
      find_board: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      find_item: { status: success, set: { item: { centre: [0.45, 0.0, 0.04], axis: [0.0, 1.0, 0.0], length: 0.2, width: 0.04 } } }
      plan: { status: success, set: { cuts: [ { position: [0.0, -0.09, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] }, { position: [0.0, -0.08, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } ], count: 2, probe: { position: [0.0, 0.05, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } } }
      press: { status: success, set: { amplitude: 0.069, height: 0.04 } }
      board_now: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      board_again: failure
      board_slid: failure
      monitor: running
      touch: success
      slipping: failure
      last_draw: success
      stroke: [failure, running]
      on_board: success
      through: [failure, success]
    expect:
      status: success
      ticked: { next_cut: 2, recover_stop: 1, lift_after_failure: 1, above_cut: 3, cut_done: 2, park_last: 1 }

  - name: a material that cannot be sliced stops the mission before any cut
    mocks:
      approach: success
      retract: success
      recover: success
      find_board: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      find_item: { status: success, set: { item: { centre: [0.45, 0.0, 0.04], axis: [0.0, 1.0, 0.0], length: 0.2, width: 0.04 } } }
      plan: { status: success, set: { cuts: [ { position: [0.0, -0.09, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] }, { position: [0.0, -0.08, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } ], count: 2, probe: { position: [0.0, 0.05, 0.02], orientation: [0.0, 1.0, 0.0, 0.0] } } }
      press: { status: failure, reason: "not_sliceable: corn: seed 001 could not cut corn (Table 6.1: Not Possible)" }
      board_now: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      board_again: failure
      board_slid: failure
      monitor: running
      touch: success
      slipping: failure
      last_draw: success
      stroke: running
      on_board: success
      through: [failure, success, failure, success]
    expect:
      status: failure
      # Asked once: a verdict is not a fault to retry.
      ticked: { press: 1, above_cut: 0, stroke: 0, park_last: 0 }

  - name: an item too short for the slices asked is refused before the knife moves to it
    mocks:
      approach: success
      retract: success
      recover: success
      find_board: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      find_item: { status: success, set: { item: { centre: [0.45, 0.0, 0.04], axis: [0.0, 1.0, 0.0], length: 0.2, width: 0.04 } } }
      plan: failure
      press: { status: success, set: { amplitude: 0.069, height: 0.04 } }
      board_now: { status: success, set: { pose: { position: [0.45, 0.0, 0.02], orientation: [1.0, 0.0, 0.0, 0.0] } } }
      board_again: failure
      board_slid: failure
      monitor: running
      touch: success
      slipping: failure
      last_draw: success
      stroke: running
      on_board: success
      through: [failure, success, failure, success]
    expect:
      status: failure
      ticked: { above_probe: 0, above_cut: 0 }

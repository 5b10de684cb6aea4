# Tree tests of the dough-rolling mission: its decisions with vision and skills mocked.
tree: ../dough_rolling.yaml
cases:
  - name: a dough already round is only probed, at five points, never rolled
    mocks:
      approach: success
      retract: success
      recover: success
      sees_workspace: success
      good_enough: failure
      done: success
      plan: failure
      roll: failure
      probe: { status: success, set: { thickness: 0.0033 } }
    expect:
      status: success
      ticked: { plan: 0, roll: 0, probe: 5, park_last: 1 }

  - name: one stroke is set down, forward, back, lift and park, then vision is asked again
    mocks:
      approach: success
      retract: success
      recover: success
      roll: [running, running, success]
      sees_workspace: success
      good_enough: failure
      # The camera sees a small lump: no volume probe yet.
      done: { status: [failure, success], set: { deviation: { area: 0.01, shape_error: 0.2, centroid: [0.5, 0.0, 0.0] } } }
      plan: { status: success, set: { stroke: { start: [0.5, 0.0, 0.0], end: [0.6, 0.0, 0.0] } } }
      probe: { status: success, set: { thickness: 0.0033 } }
    expect:
      status: success
      ticked: { done: 2, plan: 1, to_stroke: 1, set_down: 1, roll_forward: 3, roll_back: 3, lift: 1, park: 1, recover_stop: 0 }
      trace: [ "done: failure", "plan: success", "to_stroke: success", "set_down: success",
               "roll_forward: success", "roll_back: success", "lift: success", "park: success",
               "done: success" ]

  - name: a camera that cannot see the markers stops the mission before any stroke
    mocks:
      approach: success
      sees_workspace: failure
      good_enough: failure
      done: failure
      plan: failure
      roll: failure
      retract: success
      recover: success
      probe: failure
    expect:
      status: failure
      ticked: { park_first: 1, done: 0, plan: 0, roll: 0 }

  - name: a failed stroke recovers, lifts and parks the pin, then is planned again
    mocks:
      approach: success
      retract: success
      recover: success
      roll_forward: [failure, success]
      roll_back: success
      sees_workspace: success
      good_enough: failure
      done: { status: [failure, failure, success], set: { deviation: { area: 0.01, shape_error: 0.2, centroid: [0.5, 0.0, 0.0] } } }
      plan: { status: success, set: { stroke: { start: [0.5, 0.0, 0.0], end: [0.6, 0.0, 0.0] } } }
      probe: { status: success, set: { thickness: 0.0033 } }
    expect:
      status: success
      ticked: { done: 3, plan: 2, roll_forward: 2, roll_back: 1, recover_stop: 1, lift_after_failure: 1, park_after_failure: 1 }

  - name: the mission gives up after its stroke budget
    mocks:
      approach: success
      retract: success
      recover: success
      roll: success
      sees_workspace: success
      good_enough: failure
      done: { status: failure, set: { deviation: { area: 0.01, shape_error: 0.2, centroid: [0.5, 0.0, 0.0] } } }
      plan: { status: success, set: { stroke: { start: [0.5, 0.0, 0.0], end: [0.6, 0.0, 0.0] } } }
      probe: success
    max_ticks: 2000
    expect:
      status: failure
      ticked: { done: 120, plan: 120, roll_back: 120, probe: 0 }

  - name: a sheet whose probes' mean is outside the target thickness fails the mission
    mocks:
      approach: success
      retract: success
      recover: success
      sees_workspace: success
      good_enough: failure
      done: success
      plan: failure
      roll: failure
      probe: { status: success, set: { thickness: 0.009 } }
    expect:
      status: failure
      ticked: { probe: 5, thickness_in_band: 1, park_last: 0 }

  - name: a dough the planner cannot lengthen ends the loop at once, with the arm parked
    mocks:
      approach: success
      retract: success
      recover: success
      roll: success
      sees_workspace: success
      good_enough: failure
      done: failure
      plan: failure
      probe: success
    expect:
      status: failure
      ticked: { done: 1, plan: 1, give_up: 1, can_be_rolled: 1, roll: 0, probe: 0, park_last: 0 }
      trace: [ "done: failure", "plan: failure", "give_up: success", "rolling: success",
               "can_be_rolled: failure" ]

  - name: a dough no stroke can improve, within the accepted bound, is the result and is probed
    mocks:
      approach: success
      retract: success
      recover: success
      roll: success
      sees_workspace: success
      done: failure
      plan: failure
      good_enough: success
      probe: { status: success, set: { thickness: 0.0033 } }
    expect:
      status: success
      ticked: { done: 1, plan: 1, good_enough: 1, give_up: 0, roll: 0, probe: 5, park_last: 1 }
      trace: [ "done: failure", "plan: failure", "good_enough: success", "rolling: success",
               "can_be_rolled: success" ]

  - name: once the sheet covers most of the target, it is probed once for its volume
    mocks:
      approach: success
      retract: success
      recover: success
      roll: success
      sees_workspace: success
      good_enough: failure
      # 0.04 m² of the 0.045 m² target circle: past the 60 % at which the volume is probed.
      done: { status: [failure, failure, success], set: { deviation: { area: 0.04, shape_error: 0.1, centroid: [0.5, 0.0, 0.0] } } }
      plan: { status: success, set: { stroke: { start: [0.5, 0.0, 0.0], end: [0.6, 0.0, 0.0] } } }
      probe: { status: success, set: { thickness: 0.0037 } }
    expect:
      status: failure
      # 0.04 m² × 3.7 mm over the 24 cm circle is 3.27 mm at most: feasible, rolled on; the
      # final probes' mean (3.7 mm) is out of band.
      ticked: { probe_for_volume: 1, volume_probed_once: 1, roll_back: 2, final_probes: 1, thickness_in_band: 1 }
      blackboard: { volume_probed: true, early_mean: 0.0037 }

  - name: a dough too small for the target fails as soon as its volume is probed, saying so
    mocks:
      approach: success
      retract: success
      recover: success
      roll: success
      sees_workspace: success
      good_enough: failure
      done: { status: failure, set: { deviation: { area: 0.03, shape_error: 0.2, centroid: [0.5, 0.0, 0.0] } } }
      plan: { status: success, set: { stroke: { start: [0.5, 0.0, 0.0], end: [0.6, 0.0, 0.0] } } }
      # 0.03 m² × 2.5 mm is at most 1.66 mm over the 24 cm circle, far below 3.3 ± 0.2 mm.
      probe: { status: success, set: { thickness: 0.0025 } }
    expect:
      status: failure
      ticked: { probe_for_volume: 1, can_be_rolled: 0, final_probes: 0 }
      trace: [ "probe_for_volume: success", "volume_fits: failure", "roll_while_feasible: failure" ]

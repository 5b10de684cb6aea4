# Tree tests of the watched cut: the monitor is mocked (it needs the robot and never
# completes), the `cut_event` conditions are mocked by name where the event changes during
# the case, and run for real where the case puts the event on the blackboard.
tree: cut_monitor.yaml
cases:
  - name: strokes repeat until the monitor says through, which halts the running stroke
    mocks:
      approach: success
      reach_until_contact: success
      retract: success
      recover: success
      monitor: running
      slipped: failure
      stroke: [running, running, success, running]
      through: [failure, failure, failure, failure, failure, success]
    expect:
      status: success
      ticks: 6
      ticked: { through: 6, lift: 1, lift_after_slip: 0, recover_stop: 0 }
      halted: [stroke, monitor]
      trace: [ "above_slice: success", "touch: success", "stroke: success", "through: success",
               "watched_cut: success", "cut_done: success", "lift: success" ]

  - name: a slip lifts the knife and the slice is tried again, then cut through
    mocks:
      approach: success
      reach_until_contact: success
      retract: success
      recover: success
      monitor: running
      slipped: [failure, success, failure]
      was_slip: success
      stroke: running
      through: [failure, failure, success]
    expect:
      status: success
      ticked: { above_slice: 2, touch: 2, lift_after_slip: 1, lift: 1, recover_stop: 0 }
      halted: [stroke, monitor]

  - name: a stroke stopped by the force limit recovers, lifts and fails without a retry
    mocks:
      approach: success
      reach_until_contact: success
      retract: success
      recover: success
      monitor: running
      slipped: failure
      was_slip: failure
      through: failure
      stroke: [running, failure]
    expect:
      status: failure
      ticked: { stroke: 2, above_slice: 1, lift_after_slip: 0, recover_stop: 1,
                lift_after_stop: 1, lift: 0 }

  - name: twenty strokes without the cut going through give up the same way
    mocks:
      approach: success
      reach_until_contact: success
      retract: success
      recover: success
      monitor: running
      slipped: failure
      was_slip: failure
      through: failure
      stroke: success
    expect:
      status: failure
      ticked: { stroke: 20, out_of_strokes: 1, recover_stop: 1, lift: 0 }

  - name: the real condition reads the monitor's key, an event already through cuts nothing
    blackboard: { event: through }
    mocks:
      approach: success
      reach_until_contact: success
      retract: success
      recover: success
      monitor: running
      stroke: running
    expect:
      status: success
      ticks: 1
      ticked: { stroke: 0, lift: 1 }

  - name: the real condition sees a slip and every try of the slice is lifted out
    blackboard: { event: slipping }
    mocks:
      approach: success
      reach_until_contact: success
      retract: success
      recover: success
      monitor: running
      stroke: running
    expect:
      status: failure
      ticked: { above_slice: 3, stroke: 0, lift_after_slip: 3, recover_stop: 0 }

  - name: a name that is no cut event never reads as through, and the cut gives up
    blackboard: { event: sawing }
    mocks:
      approach: success
      reach_until_contact: success
      retract: success
      recover: success
      monitor: running
      stroke: success
    expect:
      status: failure
      ticked: { above_slice: 1, stroke: 20, recover_stop: 1, lift: 0 }

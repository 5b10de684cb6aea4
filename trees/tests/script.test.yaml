# BT.CPP v4 Script, ScriptCondition and UnsetBlackboard on the engine's blackboard.
tree: script.yaml
cases:
  - name: assignments are written in order and the condition sees them
    expect:
      status: success
      ticks: 1
      blackboard: { count: 3, tries: 1 }
      ticked: { enough: 1, reads_label: 1, after_unset: 1 }
      trace: ["init: success", "bump: success", "enough: success", "forget: success",
              "reads_label: failure", "after_unset: success"]

  - name: a script reads the entries it does not assign
    blackboard: { tries: 5 }
    expect:
      status: success
      blackboard: { count: 3, tries: 6 }

  - name: an assignment of another type than the entry's fails the script
    blackboard: { count: "three" }
    expect:
      status: failure
      ticked: { bump: 0, enough: 0 }
      trace: ["init: failure"]

  - name: a false last expression fails the script condition
    mocks:
      bump: success
    expect:
      status: failure
      blackboard: { count: 1, tries: 0 }
      trace: ["enough: failure"]

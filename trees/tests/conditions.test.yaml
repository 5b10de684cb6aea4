# BT.CPP v4 pre-conditions (checked in the order _failureIf, _successIf, _skipIf, _while; only
# _while while running) and post-conditions (_onSuccess/_onFailure, then _post; _onHalted).
tree: conditions.yaml
cases:
  - name: with no pre-condition holding the node runs and its post-conditions follow
    expect:
      status: success
      ticks: 5
      ticked: { step: 1, slow: 4 }
      halted: [slow]
      blackboard: { successes: 1, failures: 0, ended: 1, halted: 1, keep_going: false }
      trace: ["step: success", "stop: success", "slow: skipped", "both: success"]

  - name: _skip_if skips the node without ticking it and runs no post-condition
    blackboard: { skip: true }
    expect:
      status: success
      ticked: { step: 0 }
      blackboard: { successes: 0, failures: 0, ended: 0 }
      trace: ["step: skipped"]

  - name: _failure_if is checked before _success_if and runs _on_failure and _post
    blackboard: { fail: true, win: true, skip: true }
    expect:
      status: success
      ticked: { step: 0 }
      blackboard: { successes: 0, failures: 1, ended: 1 }
      trace: ["step: failure"]

  - name: _success_if answers for the node, then _on_success and _post run
    blackboard: { win: true }
    mocks:
      step: failure
    expect:
      status: success
      ticked: { step: 0 }
      blackboard: { successes: 1, failures: 0, ended: 1 }

  - name: a failing node runs _on_failure, not _on_success
    mocks:
      step: failure
    expect:
      status: success
      ticked: { step: 1 }
      blackboard: { successes: 0, failures: 1, ended: 1 }

  - name: a false _while skips a node before it starts, and nothing is halted
    blackboard: { keep_going: false }
    expect:
      status: success
      ticked: { slow: 0 }
      blackboard: { halted: 0 }
      trace: ["slow: skipped", "both: success"]

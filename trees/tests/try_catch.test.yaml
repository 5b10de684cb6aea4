# BT.CPP 4.10 TryCatch: all children but the last are a sequence; when one fails, the last
# (the catch block) runs to completion and the node fails whatever it returned; skipped try
# children are passed over, and a try block all skipped skips the node.
tree: try_catch.yaml
cases:
  - name: the try block succeeds and the catch block never runs
    expect:
      status: success
      ticks: 4
      ticked: { grip: 3, lift: 2, release: 0 }
      blackboard: { released: false }

  - name: a failing step runs the catch block to its end, then the node fails
    mocks:
      lift: failure
    expect:
      status: failure
      ticks: 4
      ticked: { grip: 3, lift: 1, release: 2, mark: 1 }
      blackboard: { released: true }
      trace: ["lift: failure", "release: success", "cleanup: success", "guarded: failure"]

  - name: a catch block that fails still fails the node, after running
    mocks:
      grip: failure
      release: failure
    expect:
      status: failure
      ticks: 1
      ticked: { grip: 1, lift: 0, release: 1, mark: 0 }
      trace: ["grip: failure", "release: failure", "cleanup: failure", "guarded: failure"]

  - name: skipped try steps are passed over
    mocks:
      grip: skipped
    expect:
      status: success
      ticked: { grip: 1, lift: 2, release: 0 }

  - name: a try block all skipped skips the node
    mocks:
      grip: skipped
      lift: skipped
    expect:
      status: skipped
      ticks: 1

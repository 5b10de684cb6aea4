# BT.CPP v4 ParallelAll: every child runs to completion (a completed one is not ticked
# again); then failure if at least max_failures failed, else success.
tree: parallel_all.yaml
cases:
  - name: one failure of the two allowed, and the node waits for the slowest child
    expect:
      status: success
      ticks: 4
      ticked: { short: 2, broken: 1, long: 4 }
      trace: ["broken: failure", "short: success", "long: success", "all: success"]

  - name: two failures fail it, but only once every child has completed
    mocks:
      short: failure
    expect:
      status: failure
      ticks: 4
      ticked: { short: 1, long: 4 }
      trace: ["long: success", "all: failure"]

  - name: all children skipped skip the node
    mocks:
      short: skipped
      broken: skipped
      long: skipped
    expect:
      status: skipped
      ticks: 1

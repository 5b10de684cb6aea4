# BT.CPP v4 LoopInt/LoopString as `loop`: one element a tick, Running between them, failure at
# the child's first failure, `if_empty` when the queue is used up.
tree: loop.yaml
cases:
  - name: each element is written to value before the child runs, one a tick
    expect:
      status: success
      ticks: 7
      ticked: { add: 3, not_a_knife: 3, nothing: 1 }
      blackboard: { total: 6, n: 3, dish: cup }
      trace: ["each_number: running", "each_number: success", "each_dish: success",
              "nothing: skipped"]

  - name: the loop fails at the child's first failure
    blackboard: { dishes: [plate, knife, cup] }
    expect:
      status: failure
      ticked: { not_a_knife: 2 }
      blackboard: { dish: knife }
      trace: ["not_a_knife: failure", "each_dish: failure"]

  - name: a running child keeps its element until it completes
    mocks:
      add: [success, running, success]
    expect:
      status: success
      ticks: 8
      ticked: { add: 4 }
      blackboard: { n: 3, total: 0 }

# `retry` with `give_up_on`: a failure whose reason starts with a listed code (the text before
# its first `:`) is a decision and is not asked again; any other failure is retried.
tree: retry_give_up.yaml
cases:
  - name: a fault is retried until the attempts run out
    mocks:
      press: failure
      lift: success
    expect:
      status: failure
      ticked: { press: 3, lift: 3 }

  - name: a decision ends the retry after the first attempt, ticks after it was given
    mocks:
      press: { status: failure, reason: "not_sliceable: corn: seed 001 could not cut corn" }
      lift: [running, running, success]
    expect:
      status: failure
      ticks: 3
      ticked: { press: 1, lift: 3 }
      trace: ["press: failure", "judge: failure"]

  - name: a fault, then a success
    mocks:
      press: { status: [failure, success], reason: "force_limit: 31.0 N > 30.0 N" }
      lift: success
    expect:
      status: success
      ticked: { press: 2, lift: 1 }

  - name: only the whole code counts, not a code it starts with
    mocks:
      press: { status: failure, reason: "not_sliceable_yet: still frozen" }
      lift: success
    expect:
      status: failure
      ticked: { press: 3 }

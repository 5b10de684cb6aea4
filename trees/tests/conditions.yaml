# Pre- and post-conditions on ordinary nodes: a step that may be skipped, failed or succeeded
# by its conditions, and a long wait that runs only while `keep_going` holds.
name: conditions
blackboard:
  skip: false
  fail: false
  win: false
  keep_going: true
  successes: 0
  failures: 0
  ended: 0
  halted: 0
tree:
  sequence:
    - force_success:
        child:
          always_success:
            name: step
            _skip_if: skip
            _failure_if: fail
            _success_if: win
            _on_success: successes = successes + 1
            _on_failure: failures = failures + 1
            _post: ended = ended + 1
    - parallel:
        name: both
        children:
          - wait:
              name: slow
              seconds: 1.0
              _while: keep_going
              _on_halted: halted = halted + 1
          - delay:
              seconds: 0.03
              child: { script: { name: stop, code: keep_going = false } }

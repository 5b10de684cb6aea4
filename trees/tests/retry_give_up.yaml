# A retry that tells a decision from a fault: a flaky step is run again, but a failure whose
# code is listed in `give_up_on` ends the retry at once.
name: retry_give_up
tree:
  retry:
    name: judge
    attempts: 3
    give_up_on: [not_sliceable, invalid_input]
    child:
      fallback:
        - wait: { name: press, seconds: 0.1 }
        - sequence:
            - wait: { name: lift, seconds: 0.1 }
            - always_failure: { name: again }

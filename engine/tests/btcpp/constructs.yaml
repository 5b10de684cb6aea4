# Imported from BehaviorTree.CPP XML tests/btcpp/constructs.xml by `sous import`.
# Check it with `sous check`; nodes sous does not know are listed there.
name: Kitchen
tree:
  sequence:
    name: main
    children:
      - script: { name: init, code: "orders = 0; tries = 0; mode = \"bake\"; log = \"\"; herb = \"thyme\"" }
      - set_blackboard: { key: limit, value: 3 }
      - reactive_sequence:
          - check: { expr: "orders < limit" }
          - always_success
      - fallback:
          - always_failure
          - reactive_fallback:
              - always_failure
              - script: { code: "log = log + \"f\"" }
      - sequence_with_memory:
          - repeat:
              count: 2
              child:
                script: { code: "orders += 1" }
      - parallel:
          failure_count: 1
          success_count: 2
          children:
            - wait: { seconds: 0.02 }
            - delay:
                seconds: 0.01
                child: always_success
      - retry:
          attempts: 3
          child:
            timeout:
              seconds: 0.5
              child:
                script_condition: { code: "tries = tries + 1; tries >= 2" }
      - if_then_else:
          - check: { expr: "mode == \"bake\"" }
          - script: { code: "log = log + \"b\"" }
          - script: { code: "log = log + \"x\"" }
      - while_do_else:
          - always_failure
          - always_failure
          - script: { code: "log = log + \"w\"" }
      - switch:
          cases: [cut, bake, roll]
          variable: $mode
          children:
            - script: { code: "log = log + \"c\"" }
            - script: { name: baking, code: "log = log + \"s\"" }
            - script: { code: "log = log + \"r\"" }
            - always_failure
      - inverter:
          child:
            force_failure:
              child: always_success
      - force_success:
          child:
            keep_running_until_failure:
              child:
                check: { expr: "orders < 2" }
      - run_once:
          then_skip: true
          child:
            script: { code: "log = log + \"o\"" }
      - precondition:
          else: failure
          if: "orders == 2"
          child:
            unset_blackboard: { key: limit }
      - subtree: { tree: plate, count: $orders, plated: $served }
      - subtree: { tree: garnish, herb: $herb, log: $log }
      - subtree: { tree: garnish, herb: basil, log: $log }
      - always_success: { name: done, _skip_if: "orders > 5", _on_success: "log = log + \"!\"", _post: "finished = true" }
subtrees:
  garnish:
    ports: { herb: in, log: inout }
    tree:
      script: { code: "log = log + herb" }
  plate:
    ports: { count: in, plated: out }
    tree:
      script: { code: "plated = count * 10" }

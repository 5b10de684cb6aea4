# Scripts write the blackboard, a script condition decides on its last expression, and an
# unset entry reads as never written.
name: script
blackboard:
  tries: 0
tree:
  sequence:
    - script: { name: init, code: 'count = 1; label = "start"' }
    - script: { name: bump, code: 'count += 2; tries = tries + 1' }
    - script_condition: { name: enough, code: 'count >= 3' }
    - unset_blackboard: { name: forget, key: label }
    - fallback:
        children:
          - check: { name: reads_label, expr: 'label == "start"' }
          - always_success: { name: after_unset }

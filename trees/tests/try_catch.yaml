# Try to grip and lift; when either fails, release what is held, then report the failure.
name: try_catch
blackboard:
  released: false
tree:
  try_catch:
    name: guarded
    children:
      - wait: { name: grip, seconds: 0.02 }
      - wait: { name: lift, seconds: 0.01 }
      - sequence:
          name: cleanup
          children:
            - wait: { name: release, seconds: 0.01 }
            - set_blackboard: { name: mark, key: released, value: true }

# A script that does not parse, a post-condition assigning a field, a pre-condition that
# assigns, and a misspelt condition key: each refused where it is written.
tree:
  sequence:
    - script: { code: 'count = (1' }
    - always_success: { _on_success: 'pose.x = 1' }
    - always_success: { _skip_if: 'done = true' }
    - always_success: { _skipif: 'true' }

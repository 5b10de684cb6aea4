tree:
  sequence:
    - alway_success

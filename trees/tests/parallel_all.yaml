# Three branches that all run to the end; two failures would fail the whole.
name: parallel_all
tree:
  parallel_all:
    name: all
    max_failures: 2
    children:
      - wait: { name: short, seconds: 0.01 }
      - always_failure: { name: broken }
      - wait: { name: long, seconds: 0.03 }

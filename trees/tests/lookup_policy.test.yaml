# lookup_policy reads the shipped table: cucumber's w (31.4 N) is level 7, learned on
# cucumber; banana's (9.7 N) level 5; a level the table lacks borrows the nearest (levels 3,
# 6, 8 and 9 have none: their foods' learning did not end on a policy that cuts through).
tree: lookup_policy.yaml
cases:
  - name: a cucumber-hard item gets the policy learned on cucumber
    expect:
      status: success
      blackboard:
        level: 7
        theta: [-0.003426496612837053, 0.8022059995743405, 0.15063517582643215, 0.4518826390046241]

  - name: a banana-soft item gets banana's
    blackboard: { w: 9.74 }
    expect:
      status: success
      blackboard: { level: 5 }

  - name: a potato-hard item (level 9, not learned) borrows the nearest level, carrot's
    blackboard: { w: 103.4 }
    expect:
      status: success
      blackboard: { level: 10 }

  - name: a hardness that is not a force fails, it is not read as soft
    blackboard: { w: -3.0 }
    expect:
      status: failure

# lookup_policy reads the shipped table: cucumber's w (31.4 N) is level 7, learned on
# cucumber; banana's (9.7 N) level 5; a level the table lacks borrows the nearest, the softer
# of two as near (level 3 has no catalogue food; level 6's only one, broccoli, cannot be
# cut through by a press under the cell's 30 N limit).
tree: lookup_policy.yaml
cases:
  - name: a cucumber-hard item gets the policy learned on cucumber
    expect:
      status: success
      blackboard:
        level: 7
        theta: [0.061036507457940176, 0.7158926594979138, 0.09982254378047789, 0.2705547610380587]

  - name: a banana-soft item gets banana's
    blackboard: { w: 9.74 }
    expect:
      status: success
      blackboard: { level: 5 }

  - name: a potato-hard item (level 9) gets the policy learned on old carrot, of its level
    blackboard: { w: 103.4 }
    expect:
      status: success
      blackboard: { level: 9 }

  - name: a broccoli-hard item (level 6, not learned) borrows the softer of its two neighbours, banana's
    blackboard: { w: 16.5 }
    expect:
      status: success
      blackboard: { level: 5 }

  - name: a hardness that is not a force fails, it is not read as soft
    blackboard: { w: -3.0 }
    expect:
      status: failure

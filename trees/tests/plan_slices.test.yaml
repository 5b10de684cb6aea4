# The cuts: the heel 1 cm from the item's −y end, then one every thickness, the blade across
# the axis (the tool pointing down, turned 0° about z for an item along y); the clearance
# above the board from the item's width.
tree: plan_slices.yaml
cases:
  - name: three slices of a cucumber take four cuts, the first trimming its end
    expect:
      status: success
      blackboard:
        count: 4
        clearance: 0.06
        cuts:
          - { position: [0.4, -0.09, 0.04], orientation: [0.0, 1.0, 0.0, 0.0] }
          - { position: [0.4, -0.08, 0.04], orientation: [0.0, 1.0, 0.0, 0.0] }
          - { position: [0.4, -0.07, 0.04], orientation: [0.0, 1.0, 0.0, 0.0] }
          - { position: [0.4, -0.06, 0.04], orientation: [0.0, 1.0, 0.0, 0.0] }

  - name: a round item is cleared by its width, whatever axis the camera saw
    blackboard:
      item: { centre: [0.4, 0.0, 0.035], axis: [1.0, 0.0, 0.0], length: 0.083, width: 0.081 }
    expect:
      status: success
      blackboard: { count: 4, clearance: 0.101 }

  - name: slices that do not fit the item fail, they are not cut short
    blackboard: { slices: 30 }
    expect:
      status: failure

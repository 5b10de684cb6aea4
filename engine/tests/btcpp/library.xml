<?xml version="1.0" encoding="UTF-8"?>
<!-- Subtrees for constructs.xml: one with ports declared in the model, one inferred. -->
<root BTCPP_format="4">
  <BehaviorTree ID="Plate">
    <Script code="plated := count * 10"/>
  </BehaviorTree>
  <BehaviorTree ID="Garnish">
    <Script code="log := log + herb"/>
  </BehaviorTree>
  <TreeNodesModel>
    <SubTree ID="Plate">
      <input_port name="count"/>
      <output_port name="plated"/>
    </SubTree>
  </TreeNodesModel>
</root>

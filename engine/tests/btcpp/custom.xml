<?xml version="1.0" encoding="UTF-8"?>
<!-- Nodes sous does not have, kept by name for `sous check` to list, and BT.CPP spellings
     read as their sous equivalents. No main_tree_to_execute: the first tree is the main one. -->
<root BTCPP_format="4">
  <BehaviorTree ID="Serve">
    <SequenceStar>
      <Action ID="OpenGripper" width="0.08"/>
      <AsyncSequence name="reach">
        <ApproachObject name="approach" target="{@plate}" speed="0.25"/>
        <IsObjectGrasped name="approach"/>
      </AsyncSequence>
      <Script code="passes := 3"/>
      <SubTree ID="Wipe" _autoremap="1"/>
      <ParallelAll max_failures="1">
        <AlwaysSuccess/>
      </ParallelAll>
    </SequenceStar>
  </BehaviorTree>
  <BehaviorTree ID="Wipe">
    <Sequence>
      <MoveCloth passes="{passes}" pose="{@plate}"/>
      <Script code="@wiped := true"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="MoveCloth">
      <input_port name="passes"/>
      <input_port name="pose"/>
    </Action>
  </TreeNodesModel>
</root>

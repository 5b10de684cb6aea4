<?xml version="1.0" encoding="UTF-8"?>
<!-- Every BT.CPP built-in sous maps, in one tree that computes into the blackboard: the
     import test checks the YAML it gives and what a run of that YAML leaves behind. -->
<root BTCPP_format="4" main_tree_to_execute="Kitchen">
  <include path="library.xml"/>
  <BehaviorTree ID="Kitchen">
    <Sequence name="main">
      <Script name="init" code="orders := 0; tries := 0; mode := 'bake'; log := ''; herb := 'thyme'"/>
      <SetBlackboard output_key="limit" value="3"/>
      <ReactiveSequence>
        <ScriptCondition code="orders &lt; limit"/>
        <AlwaysSuccess/>
      </ReactiveSequence>
      <Fallback>
        <AlwaysFailure/>
        <ReactiveFallback>
          <AlwaysFailure/>
          <Script code="log := log + 'f'"/>
        </ReactiveFallback>
      </Fallback>
      <SequenceWithMemory>
        <Repeat num_cycles="2">
          <Script code="orders += 1"/>
        </Repeat>
      </SequenceWithMemory>
      <Parallel success_count="2" failure_count="1">
        <Sleep msec="20"/>
        <Delay delay_msec="10">
          <AlwaysSuccess/>
        </Delay>
      </Parallel>
      <RetryUntilSuccessful num_attempts="3">
        <Timeout msec="500">
          <ScriptCondition code="tries := tries + 1; tries &gt;= 2"/>
        </Timeout>
      </RetryUntilSuccessful>
      <IfThenElse>
        <ScriptCondition code="mode == 'bake'"/>
        <Script code="log := log + 'b'"/>
        <Script code="log := log + 'x'"/>
      </IfThenElse>
      <WhileDoElse>
        <AlwaysFailure/>
        <AlwaysFailure/>
        <Script code="log := log + 'w'"/>
      </WhileDoElse>
      <Switch3 variable="{mode}" case_1="cut" case_2="bake" case_3="roll">
        <Script code="log := log + 'c'"/>
        <Script name="baking" code="log := log + 's'"/>
        <Script code="log := log + 'r'"/>
        <AlwaysFailure/>
      </Switch3>
      <Inverter>
        <ForceFailure>
          <AlwaysSuccess/>
        </ForceFailure>
      </Inverter>
      <ForceSuccess>
        <KeepRunningUntilFailure>
          <ScriptCondition code="orders &lt; 2"/>
        </KeepRunningUntilFailure>
      </ForceSuccess>
      <RunOnce then_skip="true">
        <Script code="log := log + 'o'"/>
      </RunOnce>
      <Precondition if="orders == 2" else="FAILURE">
        <UnsetBlackboard key="limit"/>
      </Precondition>
      <SubTree ID="Plate" count="{orders}" plated="{served}"/>
      <SubTree ID="Garnish" _autoremap="true"/>
      <SubTree ID="Garnish" log="{=}" herb="basil"/>
      <AlwaysSuccess name="done" _skipIf="orders &gt; 5" _onSuccess="log := log + '!'"
                     _post="finished := true"/>
    </Sequence>
  </BehaviorTree>
</root>

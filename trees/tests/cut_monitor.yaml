# One slice under the cut event monitor (seed 001 §5.3.2): saw strokes until the monitor says
# through; a slip lifts the knife and tries that slice again; any other stop of the cut (a
# force-limit stop, strokes used up) recovers, lifts and fails without trying again.
name: cut_monitor
blackboard:
  event: in_air
  gave_up: false
tree:
  sequence:
    - retry:
        name: slice_tries
        attempts: 3
        child:
          fallback:
            - sequence:
                - approach: { name: above_slice, to: home }
                - reach_until_contact: { name: touch, threshold: 1.0 }
                - parallel:
                    name: watched_cut
                    success_count: 1
                    children:
                      - monitor_cut: { name: monitor, event: $event }
                      - keep_running_until_failure:
                          name: slip_watch
                          child:
                            inverter:
                              child:
                                cut_event: { name: slipped, is: slipping, event: $event }
                      - reactive_fallback:
                          name: saw_until_through
                          children:
                            - cut_event: { name: through, is: through, event: $event }
                            - sequence:
                                - repeat:
                                    name: strokes
                                    count: 20
                                    child: { slice: { name: stroke, height: 0.01 } }
                                - always_failure: { name: out_of_strokes }
            # Not a slip: stop trying (the retry ends on this success, the check below fails).
            - sequence:
                - inverter:
                    child:
                      cut_event: { name: was_slip, is: slipping, event: $event }
                - set_blackboard: { name: give_up, key: gave_up, value: true }
            # A slip: lift and try the slice again.
            - sequence:
                - retract: { name: lift_after_slip, height: 0.05 }
                - always_failure
    - fallback:
        - check: { name: cut_done, expr: "!gave_up" }
        - sequence:
            - recover: { name: recover_stop }
            - retract: { name: lift_after_stop, height: 0.05 }
            - always_failure
    - retract: { name: lift, height: 0.05 }

# A string port given a word outside its choices.
blackboard: { hot: true }
tree:
  precondition: { if: "hot", else: skiped, child: always_success }

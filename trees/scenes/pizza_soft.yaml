# Pizza mission with a softer, runnier dough: yield stress 300 Pa, viscosity 6·10³ Pa·s
# (the defaults are 500 Pa and 10⁴ Pa·s: orders of magnitude, see the dough model).
extends: pizza_ball.yaml

dough:
  law: { yield_stress: 300.0, viscosity: 6.0e3 }

# Pizza mission with a stiffer dough: yield stress 800 Pa, viscosity 2·10⁴ Pa·s.
extends: pizza_ball.yaml

dough:
  law: { yield_stress: 800.0, viscosity: 2.0e4 }

team: Example
extends: missing-base.yaml
roles:
  chase: {move: toward(ball), kick: can_kick}
assign:
  - chase: {rest: true}

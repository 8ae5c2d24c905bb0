team: Example
roles:
  chase: {move: toward(ball)}
  guard: {move: toward(own_goal)}
assign:
  - learn:
      actions: [chase, guard]
      state:
        near: {value: dist(ball) < 0.5, range: [0, 2], tiles: 2}
      model: other-team.npz

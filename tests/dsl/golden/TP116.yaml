team: Example
roles:
  chase: {move: toward(ball)}
  guard: {move: toward(own_goal)}
assign:
  - learn:
      actions: [chase, guard]
      state:
        ball_distance: dist(ball)

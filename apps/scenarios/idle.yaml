team: Idle
description: >
  Robots that stand still where they are put: the opponent of a scenario that tests a team on
  its own (the default `opponent` of scenario files).
roles:
  stand: me
assign:
  - stand: {rest: true}

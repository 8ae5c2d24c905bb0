team: StaticTeam
description: >
  The paper's first remedy, static role assignment: every role is fixed by player number. The
  goalie is 0, the defender 1, the attacker 3 (the robot behind the ball at kick-off) and the
  secondary attackers 2 and 4. If the attacker fails, nobody attacks.
extends: base/paper-roles.yaml
assign:
  - goalie: {player: 0}
  - defender: {player: 1}
  - attacker: {player: 3}
  - support: {players: [2, 4]}

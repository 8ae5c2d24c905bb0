# The rules of stock TeamBots 2.0e SoccerBots (robocup.dsc), where they differ from teamplay's
# defaults, which are SoccerBots as the paper modified it (docs/fidelity.md plays the cross
# table with these):
#
#   teamplay match aik-homog schema-demo --rules examples/teambots.rules.yaml
#   python benchmarks/cross_table.py --rules examples/teambots.rules.yaml
noise: 0.0                  # the robots sense exactly: the paper added the Gaussian noise
kick_noise: 0.0             # a kick leaves along the heading, but the noisy ball turns every
push_turn: 0.1              #   push and kick counter-clockwise by U[0, 0.1) rad
free_ball_spot: centre      # a stuck ball goes to the centre spot,
free_ball_clearance: 0.0    #   and no robot is moved;
free_ball_distance: 0.02    # stuck: moving under 1 mm a step on average, so within 2 cm of one
                            #   point for the 2 s (40 steps of at most 1 mm, there and back)

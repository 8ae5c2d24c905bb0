# The rules of stock TeamBots 2.0e SoccerBots (robocup.dsc), where they differ from teamplay's
# defaults, which are SoccerBots as the paper modified it:
#
#   teamplay match aik-homog schema-demo --rules examples/teambots.rules.yaml
#   python benchmarks/cross_table.py --rules examples/teambots.rules.yaml
noise: 0.0        # the robots sense exactly: the paper added the Gaussian noise
kick_noise: 0.0   # a kick leaves along the heading ...
push_turn: 0.1    # ... but the noisy ball turns every push and kick counter-clockwise by U[0, 0.1) rad

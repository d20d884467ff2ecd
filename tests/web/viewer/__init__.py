"""The viewer's pure helpers, one test file per module of cartpole_ftc.viewer."""

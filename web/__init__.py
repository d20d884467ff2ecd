"""The browser pages of cartpole-ftc (served by cartpole_ftc.viewer.pages)."""

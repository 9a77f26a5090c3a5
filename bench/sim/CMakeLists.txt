# Simulator benchmark (camera frames per second).

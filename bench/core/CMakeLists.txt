# Exploration-core benchmark (perception, planning step, references).

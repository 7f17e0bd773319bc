# Shader graph tests: no GL, no engine.

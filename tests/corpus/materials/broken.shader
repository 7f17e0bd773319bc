// Does not parse: the Properties block is never closed.
Shader "Test/Broken" {
    Properties {
        _Color ("Color", Color) = (1, 1, 1, 1)

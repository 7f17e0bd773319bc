Shader "Broken/NoSubShader" {
    Properties {
        _Gloss ("Gloss", Float) = 0.5
    }
    Fallback "Loom/VertexLit"
}

Material "Broken/NotAShader" {
}

#version 330 core
// Depth is all the shadow map needs.
void main() {}

// Compiles tests/support/precompiled.h once into the precompiled header every suite reuses
// (GoogleTest's gtest_main provides main; this program holds no test).

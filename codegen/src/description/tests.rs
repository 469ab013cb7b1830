//! Unit tests of lumping and loading.

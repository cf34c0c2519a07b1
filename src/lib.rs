//! End-to-end tests of Shutter live in tests/.

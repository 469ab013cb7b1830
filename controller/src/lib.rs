//! The paper's neural-network-compensated tracking controller (no_std, no heap).
#![cfg_attr(not(feature = "std"), no_std)]

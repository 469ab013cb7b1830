//! Test support: the independent numeric rigid-body oracle used only to check generated models.

pub mod oracle;

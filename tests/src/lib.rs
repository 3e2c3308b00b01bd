//! Shared helpers for the end-to-end tests (none yet: each test file stands alone).

pub(crate) mod heat;

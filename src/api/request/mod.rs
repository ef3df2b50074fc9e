//! Reading a request: the reader (every error collected with its JSON pointer), the body
//! extractor, GET queries and CSV bodies.

pub mod body;
pub mod csv_input;
pub mod declare;
pub mod input;
pub mod json;
pub mod pointer;
pub mod query;
pub mod schema;

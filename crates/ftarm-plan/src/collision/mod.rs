//! The collision world of a robot and a scene, on parry: configuration queries and edge
//! validity (sampled or certified).

pub(crate) mod chord;
pub mod convert;
pub mod edge;
pub mod enclosing;
pub mod hull;
pub mod mesh_io;
pub mod narrow;
pub mod never_collide;
pub mod obstacle;
pub mod path;
pub mod query;
pub mod shape;
pub mod world;

pub use edge::{EdgeCheck, EdgeMode};
pub use obstacle::Obstacle;
pub use path::PathCheck;
pub use query::Clearance;
pub use shape::ShapeSpec;
pub use world::{CollisionData, CollisionWorld, Object, WorldOptions};

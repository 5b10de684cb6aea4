//! sous-sim: the simulated kitchen cell. The only crate that knows the simulated world: the
//! Rapier multibody arm, tools, table and board, dough and food models, and the camera.

#![warn(missing_docs)]

pub mod arm;
pub mod bench;
pub mod calibrate;
pub mod camera;
pub mod cell;
pub mod cell_camera;
pub mod contact;
pub mod demo;
pub mod dough;
pub mod faults;
pub mod food;
pub mod locate;
pub mod safety;
pub mod scene;
pub mod sensors;
pub mod tools;
pub mod world;

pub use cell::{Cell, CellBuilder, CellError, ModelHandle, CONTROL_DT};
pub use scene::{Scene, SceneError};

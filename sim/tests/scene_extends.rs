//! `extends:`: a shipped scene that says only what differs loads as its base with those fields
//! replaced; an error names the file that wrote the field, at its line; cycles, missing bases
//! and a wrong `extends:` are refused at their place.

use std::path::{Path, PathBuf};

use sous_sim::{Scene, SceneError};

fn shipped(name: &str) -> Scene {
    Scene::load(&Path::new("../trees/scenes").join(name)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_derived_scene_is_its_base_with_the_fields_it_states() {
    let cucumber = shipped("slicing_cucumber.yaml");
    let tofu = shipped("slicing_tofu.yaml");
    assert_eq!(tofu.items[0].food, "tofu");
    assert_eq!(
        Scene {
            items: cucumber.items.clone(),
            ..tofu.clone()
        },
        cucumber
    );

    let ball = shipped("pizza_ball.yaml");
    let off = shipped("pizza_offcentre.yaml");
    // A map merges field by field: only the centre changed, the volume stayed.
    let dough = off.dough.as_ref().expect("dough");
    assert_eq!(
        dough["centre"],
        serde_yaml::from_str::<serde_yaml::Value>("[0.52, -0.02]").unwrap()
    );
    assert_eq!(
        dough["volume"],
        ball.dough.as_ref().expect("dough")["volume"]
    );
    assert_eq!(
        Scene {
            dough: ball.dough.clone(),
            ..off
        },
        ball
    );

    let blind = shipped("pizza_blind.yaml");
    let camera = blind.camera.as_ref().expect("camera");
    assert_eq!(camera.width, ball.camera.as_ref().expect("camera").width);
    assert_ne!(Some(camera), ball.camera.as_ref());
}

/// A folder with the default pizza scene as `base.yaml` and `files` beside it.
fn folder(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("extends-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    std::fs::copy("../trees/scenes/pizza_ball.yaml", dir.join("base.yaml")).expect("copy");
    for (file, text) in files {
        std::fs::write(dir.join(file), text).expect("write");
    }
    dir
}

fn error(dir: &Path, file: &str) -> (String, usize, usize, String) {
    match Scene::load(&dir.join(file)) {
        Ok(_) => panic!("{file} loaded"),
        Err(SceneError::Invalid {
            file,
            line,
            column,
            message,
        }) => {
            let name = Path::new(&file)
                .file_name()
                .expect("name")
                .to_string_lossy()
                .into_owned();
            (name, line, column, message)
        }
        Err(e) => panic!("no place: {e}"),
    }
}

#[test]
fn errors_name_the_file_and_line_that_wrote_the_field() {
    let dir = folder(
        "errors",
        &[
            (
                "range.yaml",
                "# A dough too small.\nextends: base.yaml\ndough:\n  diameter: -0.1\n",
            ),
            ("typo.yaml", "extends: base.yaml\ncamera:\n  exposur: 1.0\n"),
            ("camera.yaml", "extends: base.yaml\n\ncamera:\n  width: 0\n"),
            ("nested.yaml", "extends: range.yaml\nseed: 4\n"),
            ("missing.yaml", "seed: 1\nextends: nowhere.yaml\n"),
            ("cycle_a.yaml", "extends: cycle_b.yaml\n"),
            ("cycle_b.yaml", "extends: cycle_a.yaml\n"),
            ("number.yaml", "extends: 3\n"),
        ],
    );
    let (file, line, _, message) = error(&dir, "range.yaml");
    assert_eq!((file.as_str(), line), ("range.yaml", 4), "{message}");
    assert!(message.contains("diameter"), "{message}");
    let (file, line, _, message) = error(&dir, "typo.yaml");
    assert_eq!((file.as_str(), line), ("typo.yaml", 3), "{message}");
    assert!(message.contains("exposure"), "did you mean: {message}");
    let (file, line, _, message) = error(&dir, "camera.yaml");
    assert_eq!((file.as_str(), line), ("camera.yaml", 4), "{message}");
    // Two levels down, the error is still in the file that wrote it.
    let (file, line, _, _) = error(&dir, "nested.yaml");
    assert_eq!((file.as_str(), line), ("range.yaml", 4));
    let (file, line, _, message) = error(&dir, "missing.yaml");
    assert_eq!((file.as_str(), line), ("missing.yaml", 2));
    assert!(
        message.contains("nowhere.yaml") && message.contains("does not exist"),
        "{message}"
    );
    let (_, _, _, message) = error(&dir, "cycle_a.yaml");
    assert!(message.contains("cycle"), "{message}");
    let (file, line, _, message) = error(&dir, "number.yaml");
    assert_eq!((file.as_str(), line), ("number.yaml", 1));
    assert!(message.contains("path of a scene file"), "{message}");
    // From text alone there is no folder to find the base in: said, not guessed.
    let e = Scene::from_yaml("extends: base.yaml\n", "t.yaml").expect_err("refused");
    assert!(e.to_string().contains("read from its file"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

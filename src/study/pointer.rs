//! RFC 6901 JSON pointers into a scenario document: parse, look up, replace.

use serde_json::Value;

/// The reference tokens of a pointer (`/obstacles/0/width_m` → `["obstacles", "0",
/// "width_m"]`), unescaped; why not when it is not a pointer.
pub fn tokens(pointer: &str) -> Result<Vec<String>, String> {
    if pointer.is_empty() {
        return Err("the empty pointer names the whole scenario; name a member of it".into());
    }
    let rest = pointer
        .strip_prefix('/')
        .ok_or("a JSON pointer starts with '/'")?;
    rest.split('/')
        .map(|t| {
            if t.contains('~') && !valid_escapes(t) {
                Err(format!("'{t}' has a '~' that is not ~0 or ~1"))
            } else {
                Ok(t.replace("~1", "/").replace("~0", "~"))
            }
        })
        .collect()
}

fn valid_escapes(token: &str) -> bool {
    let b = token.as_bytes();
    b.iter()
        .enumerate()
        .all(|(i, &c)| c != b'~' || matches!(b.get(i + 1), Some(b'0' | b'1')))
}

/// The value at `pointer` in `doc`, as a mutable reference; why not when the document has no
/// such member (the pointer must name a member the document has: no creating new ones).
pub fn member_mut<'a>(doc: &'a mut Value, pointer: &str) -> Result<&'a mut Value, String> {
    let mut at = doc;
    let mut path = String::new();
    for token in tokens(pointer)? {
        path.push('/');
        path.push_str(&crate::scenario::escape_token(&token));
        at = match at {
            Value::Object(map) => map
                .get_mut(&token)
                .ok_or_else(|| format!("the scenario has no member {path}"))?,
            Value::Array(items) => {
                let len = items.len();
                let i: usize = token
                    .parse()
                    .map_err(|_| format!("{path}: '{token}' is not an array index"))?;
                items.get_mut(i).ok_or_else(|| {
                    format!("the scenario has no member {path} (the array has {len} items)")
                })?
            }
            _ => return Err(format!("{path}: the scenario's value there has no members")),
        };
    }
    Ok(at)
}

/// Replaces the member at `pointer` of `doc` by `value`.
pub fn set(doc: &mut Value, pointer: &str, value: Value) -> Result<(), String> {
    *member_mut(doc, pointer)? = value;
    Ok(())
}

/// Do the two pointers name the same member or one inside the other?
pub fn overlaps(a: &str, b: &str) -> bool {
    let inside = |outer: &str, inner: &str| {
        inner == outer
            || inner
                .strip_prefix(outer)
                .is_some_and(|r| r.starts_with('/'))
    };
    inside(a, b) || inside(b, a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn set_replaces_existing_members_only() {
        let mut doc = json!({"a": {"b~/c": 1}, "list": [{"w": 1}, {"w": 2}]});
        set(&mut doc, "/a/b~0~1c", json!(5)).unwrap();
        set(&mut doc, "/list/1/w", json!(3)).unwrap();
        set(&mut doc, "/list", json!([])).unwrap();
        assert_eq!(doc, json!({"a": {"b~/c": 5}, "list": []}));
        assert!(
            set(&mut doc, "/a/x", json!(1))
                .unwrap_err()
                .contains("no member /a/x")
        );
        assert!(
            set(&mut doc, "/list/0", json!(1))
                .unwrap_err()
                .contains("0 items")
        );
        assert!(set(&mut doc, "a", json!(1)).is_err());
        assert!(set(&mut doc, "", json!(1)).is_err());
        assert!(tokens("/a~2").is_err());
    }

    #[test]
    fn overlapping_pointers() {
        assert!(overlaps("/obstacles/0", "/obstacles/0/width_m"));
        assert!(overlaps("/slope_deg", "/slope_deg"));
        assert!(!overlaps("/obstacles/0", "/obstacles/00"));
        assert!(!overlaps("/domain/cells_x", "/domain/cells_y"));
    }
}

//! A small, safe Python pickle reader for the data files of hand models (MANO's `.pkl`).
//!
//! It runs the pickle machine (protocols 0–5) without executing anything: a global
//! (`module.name`) is a name, a call (`REDUCE`, `NEWOBJ`) records the callable and its
//! arguments, `BUILD` records the state. A few calls that build data are evaluated:
//! `_codecs.encode(text, 'latin1')` (how Python 3 writes bytes at protocols < 3),
//! `bytes()` / `bytearray(…)`, and `copyreg._reconstructor(cls, object, None)` (an
//! instance of `cls`). [`Value::to_array`] turns numpy arrays (`_reconstruct` + state, or
//! protocol 5's `_frombuffer`) and scipy sparse matrices (csc / csr, state a dict) into
//! dense [`NdArray`]s.
//!
//! Every length read from the file is checked against the bytes left, so a count cannot
//! ask for more memory than the file holds.
use super::npy::NdArray;
use std::collections::HashMap;

/// A value of the pickle machine.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    None,
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(String),
    Bytes(Vec<u8>),
    Tuple(Vec<Value>),
    List(Vec<Value>),
    Dict(Vec<(Value, Value)>),
    /// `module.name`, not resolved.
    Global(String, String),
    /// The result of calling `class` (a global) with `args`, then `BUILD`ing `state`.
    Object {
        module: String,
        name: String,
        args: Vec<Value>,
        state: Option<Box<Value>>,
    },
}

/// A pickle problem: the byte offset and what is wrong there.
#[derive(Debug, Clone, PartialEq)]
pub struct PickleError(pub String);

impl std::fmt::Display for PickleError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

type R<T> = std::result::Result<T, PickleError>;

fn err<T>(pos: usize, m: impl std::fmt::Display) -> R<T> {
    Err(PickleError(format!("pickle byte {pos}: {m}")))
}

/// One stack slot: the value and the memo key it was stored under (so that `BUILD`,
/// `APPEND` and `SETITEM` on it update the memo too).
struct Slot {
    v: Value,
    memo: Option<u64>,
}

struct Reader<'a> {
    b: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: u64) -> R<&'a [u8]> {
        let left = (self.b.len() - self.pos) as u64;
        if n > left {
            return err(self.pos, format!("length {n} is more than the {left} bytes left"));
        }
        let s = &self.b[self.pos..self.pos + n as usize];
        self.pos += n as usize;
        Ok(s)
    }
    fn u8(&mut self) -> R<u8> {
        Ok(self.take(1)?[0])
    }
    fn le(&mut self, n: usize) -> R<u64> {
        let s = self.take(n as u64)?;
        Ok(s.iter().rev().fold(0u64, |a, &x| (a << 8) | x as u64))
    }
    fn line(&mut self) -> R<&'a [u8]> {
        let rest = &self.b[self.pos..];
        match rest.iter().position(|&c| c == b'\n') {
            Some(i) => {
                let s = &rest[..i];
                self.pos += i + 1;
                Ok(s)
            }
            None => err(self.pos, "text argument without a newline"),
        }
    }
    fn line_str(&mut self) -> R<String> {
        let p = self.pos;
        let l = self.line()?;
        String::from_utf8(l.to_vec()).or_else(|_| err(p, "text argument is not UTF-8"))
    }
}

/// Decode a Python 2 `repr` string literal (`'…'` or `"…"`) to its bytes.
fn unrepr(pos: usize, s: &[u8]) -> R<Vec<u8>> {
    if s.len() < 2 || s[0] != s[s.len() - 1] || !(s[0] == b'\'' || s[0] == b'"') {
        return err(pos, "STRING argument is not a quoted literal");
    }
    let s = &s[1..s.len() - 1];
    let mut out = Vec::with_capacity(s.len());
    let mut i = 0;
    while i < s.len() {
        if s[i] != b'\\' {
            out.push(s[i]);
            i += 1;
            continue;
        }
        let c = *s
            .get(i + 1)
            .ok_or_else(|| PickleError(format!("pickle byte {pos}: escape at the end")))?;
        i += 2;
        match c {
            b'n' => out.push(b'\n'),
            b'r' => out.push(b'\r'),
            b't' => out.push(b'\t'),
            b'a' => out.push(7),
            b'b' => out.push(8),
            b'f' => out.push(12),
            b'v' => out.push(11),
            b'\\' | b'\'' | b'"' => out.push(c),
            b'x' => {
                let h = s.get(i..i + 2).and_then(|h| std::str::from_utf8(h).ok());
                let v = h.and_then(|h| u8::from_str_radix(h, 16).ok());
                match v {
                    Some(v) => out.push(v),
                    None => return err(pos, "bad \\x escape"),
                }
                i += 2;
            }
            b'0'..=b'7' => {
                let mut v = (c - b'0') as u32;
                let mut k = 0;
                while k < 2 && i < s.len() && (b'0'..=b'7').contains(&s[i]) {
                    v = v * 8 + (s[i] - b'0') as u32;
                    i += 1;
                    k += 1;
                }
                out.push(v as u8);
            }
            _ => {
                out.push(b'\\');
                out.push(c);
            }
        }
    }
    Ok(out)
}

/// Decode Python's raw-unicode-escape (protocol 0's `UNICODE` argument).
fn raw_unicode(pos: usize, s: &[u8]) -> R<String> {
    let mut out = String::new();
    let mut i = 0;
    while i < s.len() {
        if s[i] == b'\\' && i + 1 < s.len() && (s[i + 1] == b'u' || s[i + 1] == b'U') {
            let n = if s[i + 1] == b'u' { 4 } else { 8 };
            let h = s.get(i + 2..i + 2 + n).and_then(|h| std::str::from_utf8(h).ok());
            let c = h.and_then(|h| u32::from_str_radix(h, 16).ok()).and_then(char::from_u32);
            match c {
                Some(c) => out.push(c),
                None => return err(pos, "bad \\u escape"),
            }
            i += 2 + n;
        } else {
            out.push(s[i] as char);
            i += 1;
        }
    }
    Ok(out)
}

fn text_int(pos: usize, l: &[u8]) -> R<Value> {
    let s = std::str::from_utf8(l).unwrap_or("").trim().trim_end_matches('L');
    match s {
        "00" => Ok(Value::Bool(false)),
        "01" => Ok(Value::Bool(true)),
        _ => s
            .parse::<i64>()
            .map(Value::Int)
            .or_else(|_| err(pos, format!("bad integer '{s}'"))),
    }
}

fn long_le(pos: usize, b: &[u8]) -> R<Value> {
    if b.is_empty() {
        return Ok(Value::Int(0));
    }
    if b.len() > 8 {
        return err(pos, "integer wider than 64 bits");
    }
    let mut v: u64 = 0;
    for (i, &x) in b.iter().enumerate() {
        v |= (x as u64) << (8 * i);
    }
    let bits = 8 * b.len() as u32;
    let v = if bits < 64 && b[b.len() - 1] & 0x80 != 0 {
        (v | (!0u64 << bits)) as i64
    } else {
        v as i64
    };
    Ok(Value::Int(v))
}

/// Evaluate the calls that build plain data; others become [`Value::Object`].
fn call(pos: usize, f: Value, args: Vec<Value>) -> R<Value> {
    let Value::Global(m, n) = f else {
        return err(pos, "call of something that is not a global");
    };
    match (m.as_str(), n.as_str(), args.as_slice()) {
        ("_codecs", "encode", [Value::Str(s), Value::Str(enc)]) if enc == "latin1" || enc == "latin-1" => {
            let mut out = Vec::with_capacity(s.len());
            for c in s.chars() {
                if (c as u32) > 255 {
                    return err(pos, "latin1 text with a character above 255");
                }
                out.push(c as u32 as u8);
            }
            Ok(Value::Bytes(out))
        }
        ("__builtin__" | "builtins", "bytes" | "bytearray", []) => Ok(Value::Bytes(Vec::new())),
        ("__builtin__" | "builtins", "bytes" | "bytearray", [Value::Bytes(b)]) => Ok(Value::Bytes(b.clone())),
        ("copy_reg" | "copyreg", "_reconstructor", [Value::Global(cm, cn), ..]) => Ok(Value::Object {
            module: cm.clone(),
            name: cn.clone(),
            args: Vec::new(),
            state: None,
        }),
        _ => Ok(Value::Object {
            module: m,
            name: n,
            args,
            state: None,
        }),
    }
}

/// Read a pickle (protocols 0–5) into a [`Value`].
pub fn load(bytes: &[u8]) -> R<Value> {
    let mut r = Reader { b: bytes, pos: 0 };
    let mut stack: Vec<Slot> = Vec::new();
    let mut marks: Vec<usize> = Vec::new();
    let mut memo: HashMap<u64, Value> = HashMap::new();
    let slot = |v: Value| Slot { v, memo: None };
    loop {
        let at = r.pos;
        let op = r.u8()?;
        macro_rules! pop {
            () => {
                match stack.pop() {
                    Some(s) => s,
                    None => return err(at, format!("opcode {:?} on an empty stack", op as char)),
                }
            };
        }
        macro_rules! pop_mark {
            () => {{
                let m = match marks.pop() {
                    Some(m) => m,
                    None => return err(at, format!("opcode {:?} without a mark", op as char)),
                };
                if m > stack.len() {
                    return err(at, "mark above the stack");
                }
                stack.split_off(m).into_iter().map(|s| s.v).collect::<Vec<_>>()
            }};
        }
        macro_rules! sync {
            ($s:expr) => {
                if let Some(k) = $s.memo {
                    memo.insert(k, $s.v.clone());
                }
            };
        }
        match op {
            0x80 => {
                let p = r.u8()?;
                if p > 5 {
                    return err(at, format!("pickle protocol {p} (this reader knows 0 to 5)"));
                }
            }
            0x95 => {
                r.le(8)?;
            }
            b'.' => {
                return match stack.pop() {
                    Some(s) if stack.is_empty() => Ok(s.v),
                    _ => err(at, "STOP with other than one value on the stack"),
                };
            }
            b'(' => marks.push(stack.len()),
            b')' => stack.push(slot(Value::Tuple(Vec::new()))),
            b't' => {
                let items = pop_mark!();
                stack.push(slot(Value::Tuple(items)));
            }
            0x85..=0x87 => {
                let n = (op - 0x84) as usize;
                if stack.len() < n {
                    return err(at, "TUPLE on a short stack");
                }
                let items = stack.split_off(stack.len() - n).into_iter().map(|s| s.v).collect();
                stack.push(slot(Value::Tuple(items)));
            }
            b']' => stack.push(slot(Value::List(Vec::new()))),
            b'l' => {
                let items = pop_mark!();
                stack.push(slot(Value::List(items)));
            }
            b'}' => stack.push(slot(Value::Dict(Vec::new()))),
            b'd' => {
                let items = pop_mark!();
                if items.len() % 2 != 0 {
                    return err(at, "DICT with an odd number of items");
                }
                let mut it = items.into_iter();
                let mut d = Vec::new();
                while let (Some(k), Some(v)) = (it.next(), it.next()) {
                    d.push((k, v));
                }
                stack.push(slot(Value::Dict(d)));
            }
            0x8f => stack.push(slot(Value::List(Vec::new()))),
            b'a' | b'e' | 0x90 => {
                let items = if op == b'a' { vec![pop!().v] } else { pop_mark!() };
                let Some(top) = stack.last_mut() else {
                    return err(at, "APPEND on an empty stack");
                };
                match &mut top.v {
                    Value::List(l) => l.extend(items),
                    _ => return err(at, "APPEND to something that is not a list"),
                }
                sync!(top);
            }
            0x91 => {
                let items = pop_mark!();
                stack.push(slot(Value::List(items)));
            }
            b's' | b'u' => {
                let items = if op == b's' {
                    let v = pop!().v;
                    let k = pop!().v;
                    vec![k, v]
                } else {
                    pop_mark!()
                };
                if items.len() % 2 != 0 {
                    return err(at, "SETITEMS with an odd number of items");
                }
                let Some(top) = stack.last_mut() else {
                    return err(at, "SETITEM on an empty stack");
                };
                let Value::Dict(d) = &mut top.v else {
                    return err(at, "SETITEM on something that is not a dict");
                };
                let mut it = items.into_iter();
                while let (Some(k), Some(v)) = (it.next(), it.next()) {
                    match d.iter_mut().find(|(kk, _)| *kk == k) {
                        Some(e) => e.1 = v,
                        None => d.push((k, v)),
                    }
                }
                sync!(top);
            }
            b'N' => stack.push(slot(Value::None)),
            0x88 => stack.push(slot(Value::Bool(true))),
            0x89 => stack.push(slot(Value::Bool(false))),
            b'I' | b'L' => {
                let l = r.line()?;
                stack.push(slot(text_int(at, l)?));
            }
            b'J' => {
                let v = r.le(4)? as u32 as i32;
                stack.push(slot(Value::Int(v as i64)));
            }
            b'K' => {
                let v = r.u8()?;
                stack.push(slot(Value::Int(v as i64)));
            }
            b'M' => {
                let v = r.le(2)?;
                stack.push(slot(Value::Int(v as i64)));
            }
            0x8a | 0x8b => {
                let n = if op == 0x8a { r.u8()? as u64 } else { r.le(4)? };
                let b = r.take(n)?;
                stack.push(slot(long_le(at, b)?));
            }
            b'F' => {
                let s = r.line_str()?;
                let v: f64 = s.trim().parse().or_else(|_| err(at, format!("bad float '{s}'")))?;
                stack.push(slot(Value::Float(v)));
            }
            b'G' => {
                let b = r.take(8)?;
                stack.push(slot(Value::Float(f64::from_be_bytes(b.try_into().unwrap_or([0; 8])))));
            }
            b'S' => {
                let l = r.line()?;
                stack.push(slot(Value::Bytes(unrepr(at, l)?)));
            }
            b'T' | b'U' | b'B' | b'C' | 0x8e | 0x96 => {
                let n = match op {
                    b'U' | b'C' => r.u8()? as u64,
                    b'T' | b'B' => r.le(4)?,
                    _ => r.le(8)?,
                };
                let b = r.take(n)?;
                stack.push(slot(Value::Bytes(b.to_vec())));
            }
            b'V' => {
                let l = r.line()?;
                stack.push(slot(Value::Str(raw_unicode(at, l)?)));
            }
            b'X' | 0x8c | 0x8d => {
                let n = match op {
                    0x8c => r.u8()? as u64,
                    b'X' => r.le(4)?,
                    _ => r.le(8)?,
                };
                let b = r.take(n)?;
                let s = String::from_utf8(b.to_vec()).or_else(|_| err(at, "text is not UTF-8"))?;
                stack.push(slot(Value::Str(s)));
            }
            0x97 => return err(at, "out-of-band buffer (NEXT_BUFFER): not in the file"),
            0x98 => {}
            b'c' => {
                let m = r.line_str()?;
                let n = r.line_str()?;
                stack.push(slot(Value::Global(m, n)));
            }
            0x93 => {
                let n = pop!().v;
                let m = pop!().v;
                match (m, n) {
                    (Value::Str(m), Value::Str(n)) => stack.push(slot(Value::Global(m, n))),
                    _ => return err(at, "STACK_GLOBAL of non-strings"),
                }
            }
            b'R' | 0x81 => {
                let args = pop!().v;
                let f = pop!().v;
                let Value::Tuple(args) = args else {
                    return err(at, "call arguments are not a tuple");
                };
                stack.push(slot(call(at, f, args)?));
            }
            0x92 => {
                let _kwargs = pop!();
                let args = pop!().v;
                let f = pop!().v;
                let Value::Tuple(args) = args else {
                    return err(at, "NEWOBJ_EX arguments are not a tuple");
                };
                stack.push(slot(call(at, f, args)?));
            }
            b'b' => {
                let state = pop!().v;
                let Some(top) = stack.last_mut() else {
                    return err(at, "BUILD on an empty stack");
                };
                match &mut top.v {
                    Value::Object { state: s, .. } => *s = Some(Box::new(state)),
                    _ => return err(at, "BUILD on something that is not an object"),
                }
                sync!(top);
            }
            b'p' | b'q' | b'r' | 0x94 => {
                let k = match op {
                    b'p' => {
                        let s = r.line_str()?;
                        s.trim().parse::<u64>().or_else(|_| err(at, "bad memo key"))?
                    }
                    b'q' => r.u8()? as u64,
                    b'r' => r.le(4)?,
                    _ => memo.len() as u64,
                };
                let Some(top) = stack.last_mut() else {
                    return err(at, "PUT on an empty stack");
                };
                top.memo = Some(k);
                memo.insert(k, top.v.clone());
            }
            b'g' | b'h' | b'j' => {
                let k = match op {
                    b'g' => {
                        let s = r.line_str()?;
                        s.trim().parse::<u64>().or_else(|_| err(at, "bad memo key"))?
                    }
                    b'h' => r.u8()? as u64,
                    _ => r.le(4)?,
                };
                let v = memo
                    .get(&k)
                    .cloned()
                    .ok_or_else(|| PickleError(format!("pickle byte {at}: memo key {k} not set")))?;
                stack.push(Slot { v, memo: Some(k) });
            }
            b'0' => {
                pop!();
            }
            b'2' => {
                let v = stack.last().map(|s| s.v.clone());
                match v {
                    Some(v) => stack.push(slot(v)),
                    None => return err(at, "DUP on an empty stack"),
                }
            }
            b'1' => {
                let _ = pop_mark!();
            }
            _ => return err(at, format!("unknown opcode 0x{op:02x}")),
        }
    }
}

impl Value {
    /// The entry `key` of a dict.
    pub fn get(&self, key: &str) -> Option<&Value> {
        match self {
            Value::Dict(d) => d.iter().find_map(|(k, v)| match k {
                Value::Str(s) if s == key => Some(v),
                Value::Bytes(b) if b == key.as_bytes() => Some(v),
                _ => None,
            }),
            _ => None,
        }
    }

    /// A numpy array or a scipy sparse matrix (csc, csr) as a dense array; `None` when the
    /// value is neither. Errors name what does not fit (dtype, shape, data length).
    pub fn to_array(&self) -> Option<R<NdArray>> {
        let Value::Object {
            module,
            name,
            args,
            state,
        } = self
        else {
            return None;
        };
        let is_np = module.starts_with("numpy");
        if is_np && name == "_reconstruct" {
            let Some(state) = state.as_deref() else {
                return Some(Err(PickleError("numpy array without state".into())));
            };
            let Value::Tuple(st) = state else {
                return Some(Err(PickleError("numpy array state is not a tuple".into())));
            };
            // (version, shape, dtype, fortran, data) or, version 0, without the version
            let st = if st.len() == 5 { &st[1..] } else { &st[..] };
            if st.len() != 4 {
                return Some(Err(PickleError("numpy array state has the wrong length".into())));
            }
            return Some(array_from(&st[0], &st[1], &st[2], &st[3]));
        }
        if is_np && name == "_frombuffer" {
            if args.len() != 4 {
                return Some(Err(PickleError("numpy _frombuffer with the wrong arguments".into())));
            }
            let fortran = Value::Bool(matches!(&args[3], Value::Str(s) if s == "F"));
            return Some(array_from(&args[2], &args[1], &fortran, &args[0]));
        }
        if module.starts_with("scipy.sparse") && (name == "csc_matrix" || name == "csr_matrix") {
            return Some(sparse_from(name == "csc_matrix", state.as_deref()));
        }
        None
    }
}

fn int_of(v: &Value) -> Option<i64> {
    match v {
        Value::Int(i) => Some(*i),
        Value::Bool(b) => Some(*b as i64),
        _ => None,
    }
}

fn shape_of(v: &Value) -> R<Vec<usize>> {
    let items = match v {
        Value::Tuple(t) | Value::List(t) => t,
        Value::Int(_) => return shape_of(&Value::Tuple(vec![v.clone()])),
        _ => return Err(PickleError("array shape is not a tuple".into())),
    };
    items
        .iter()
        .map(|x| match int_of(x) {
            Some(n) if n >= 0 => Ok(n as usize),
            _ => Err(PickleError("array shape holds a non-count".into())),
        })
        .collect()
}

/// The numpy type string (`'<f8'`, `'|u1'`) of a pickled `numpy.dtype`.
fn dtype_of(v: &Value) -> R<String> {
    let Value::Object { name, args, state, .. } = v else {
        return Err(PickleError("array dtype is not a numpy dtype".into()));
    };
    if name != "dtype" {
        return Err(PickleError(format!("array dtype is a '{name}'")));
    }
    let code = match args.first() {
        Some(Value::Str(s)) => s.clone(),
        Some(Value::Bytes(b)) => String::from_utf8_lossy(b).into_owned(),
        _ => return Err(PickleError("numpy dtype without a type code".into())),
    };
    let order = match state.as_deref() {
        Some(Value::Tuple(t)) => match t.get(1) {
            Some(Value::Str(s)) => s.clone(),
            Some(Value::Bytes(b)) => String::from_utf8_lossy(b).into_owned(),
            _ => "<".into(),
        },
        _ => "<".into(),
    };
    Ok(format!("{order}{code}"))
}

fn array_from(shape: &Value, dtype: &Value, fortran: &Value, data: &Value) -> R<NdArray> {
    let shape = shape_of(shape)?;
    let descr = dtype_of(dtype)?;
    let fortran = int_of(fortran).unwrap_or(0) != 0;
    let bytes = match data {
        Value::Bytes(b) => b.as_slice(),
        Value::Str(_) => return Err(PickleError("array data as text (unpickle with bytes)".into())),
        _ => return Err(PickleError("array data is not bytes (an object array?)".into())),
    };
    NdArray::from_bytes(&descr, shape, fortran, bytes).map_err(PickleError)
}

fn sparse_from(csc: bool, state: Option<&Value>) -> R<NdArray> {
    let s = state.ok_or_else(|| PickleError("sparse matrix without state".into()))?;
    let field = |k: &str| -> R<NdArray> {
        let v = s
            .get(k)
            .ok_or_else(|| PickleError(format!("sparse matrix without '{k}'")))?;
        v.to_array()
            .unwrap_or_else(|| Err(PickleError(format!("sparse matrix '{k}' is not an array"))))
    };
    let shape = shape_of(
        s.get("_shape")
            .ok_or_else(|| PickleError("sparse matrix without '_shape'".into()))?,
    )?;
    if shape.len() != 2 {
        return Err(PickleError("sparse matrix shape is not 2-D".into()));
    }
    let (data, indices, indptr) = (field("data")?, field("indices")?, field("indptr")?);
    let (rows, cols) = (shape[0], shape[1]);
    let major = if csc { cols } else { rows };
    let minor = if csc { rows } else { cols };
    if indptr.data.len() != major + 1 || indices.data.len() != data.data.len() {
        return Err(PickleError("sparse matrix index arrays do not fit its shape".into()));
    }
    let cells = rows
        .checked_mul(cols)
        .filter(|&n| n <= 1 << 28)
        .ok_or_else(|| PickleError("sparse matrix too large to densify".into()))?;
    let mut out = vec![0.0; cells];
    for a in 0..major {
        let (s0, s1) = (indptr.data[a], indptr.data[a + 1]);
        if !(s0 >= 0.0 && s0 <= s1 && s1 as usize <= data.data.len()) {
            return Err(PickleError("sparse matrix indptr out of range".into()));
        }
        for k in s0 as usize..s1 as usize {
            let b = indices.data[k];
            if !(b >= 0.0 && (b as usize) < minor) {
                return Err(PickleError("sparse matrix index out of range".into()));
            }
            let (r, c) = if csc { (b as usize, a) } else { (a, b as usize) };
            out[r * cols + c] += data.data[k];
        }
    }
    Ok(NdArray { shape, data: out })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Protocol 0 as Python 2 writes it: `S'…'` literals with escapes, `I` integers, memo
    /// keys, a dtype whose byte order comes from its `BUILD` state.
    #[test]
    fn python2_text_pickle() {
        let mut p = Vec::new();
        p.extend_from_slice(b"(dp0\nS'a'\np1\ncnumpy.core.multiarray\n_reconstruct\np2\n(cnumpy\nndarray\np3\n(I0\ntp4\nS'b'\np5\ntp6\nRp7\n(I1\n(I2\ntp8\ncnumpy\ndtype\np9\n(S'f8'\np10\nI0\nI1\ntp11\nRp12\n(I3\nS'<'\np13\nNNNI-1\nI-1\nI0\ntp14\nbI00\nS'");
        for x in [1.5f64, -2.0] {
            for b in x.to_le_bytes() {
                p.extend_from_slice(format!("\\x{b:02x}").as_bytes());
            }
        }
        p.extend_from_slice(b"'\np15\ntp16\nbsS'k'\np17\nI42\ns.");
        let v = load(&p).unwrap();
        let a = v.get("a").unwrap().to_array().unwrap().unwrap();
        assert_eq!(a.shape, vec![2]);
        assert_eq!(a.data, vec![1.5, -2.0]);
        assert_eq!(v.get("k"), Some(&Value::Int(42)));
        assert!(load(b"(dp0\nS'a'\n").is_err());
        assert!(load(b"\x80\x02]q\x00(K\x01K\x02e.").is_ok());
        // a length beyond the file is an error, not an allocation
        assert!(
            load(b"\x80\x04\x8e\xff\xff\xff\xff\xff\xff\xff\x7f.")
                .unwrap_err()
                .0
                .contains("bytes left")
        );
        assert!(load(b"t.").is_err());
        assert!(load(b"\x80\x09.").is_err());
    }

    #[test]
    fn repr_escapes() {
        assert_eq!(unrepr(0, br"'a\n\\\x41\'\101'").unwrap(), b"a\n\\A'A");
        assert_eq!(long_le(0, &[0xff]).unwrap(), Value::Int(-1));
        assert_eq!(
            long_le(0, &[0xff, 0xff, 0xff, 0xff, 0, 0, 0, 0]).unwrap(),
            Value::Int(4294967295)
        );
    }
}

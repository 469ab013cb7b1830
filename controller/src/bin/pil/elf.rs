//! Section sizes of a 32-bit little-endian ELF file, as `size` reports them (Berkeley format).
//!
//! text: allocated read-only sections (code, read-only data, vector table: what goes in flash);
//! data: allocated writable sections with contents (in flash and copied to RAM); bss: allocated
//! sections without contents (RAM only).

/// (text, data, bss) bytes, or what is wrong with the file.
pub fn sizes(bytes: &[u8]) -> Result<(u64, u64, u64), String> {
    let u16_at = |o: usize| -> Result<u64, String> {
        let b = bytes.get(o..o + 2).ok_or("truncated ELF header")?;
        Ok(u64::from(u16::from_le_bytes([b[0], b[1]])))
    };
    let u32_at = |o: usize| -> Result<u64, String> {
        let b = bytes.get(o..o + 4).ok_or("truncated ELF section table")?;
        Ok(u64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])))
    };
    if bytes.get(..6) != Some(b"\x7fELF\x01\x01".as_slice()) {
        return Err("not a 32-bit little-endian ELF file".into());
    }
    let shoff = u32_at(0x20)? as usize;
    let shentsize = u16_at(0x2E)? as usize;
    let shnum = u16_at(0x30)? as usize;
    let (mut text, mut data, mut bss) = (0, 0, 0);
    const SHF_WRITE: u64 = 1;
    const SHF_ALLOC: u64 = 2;
    const SHT_NOBITS: u64 = 8;
    for i in 0..shnum {
        let h = shoff + i * shentsize;
        let (kind, flags, size) = (u32_at(h + 4)?, u32_at(h + 8)?, u32_at(h + 20)?);
        if flags & SHF_ALLOC == 0 {
            continue;
        }
        if kind == SHT_NOBITS {
            bss += size;
        } else if flags & SHF_WRITE != 0 {
            data += size;
        } else {
            text += size;
        }
    }
    Ok((text, data, bss))
}

"""TLS for the headset server off loopback: a self-signed certificate made on first run, its fingerprint.

A WebXR page needs a secure context (``https://`` or ``localhost``) and a page on https may only open
``wss://`` sockets, so ``hoov-edge run --host ADDR`` serves both over TLS. The certificate is made once
(``openssl`` when on the PATH, else the ``cryptography`` package), kept in the user's config directory
(``$XDG_CONFIG_HOME/hoov-edge/tls``, mode 0600 for the key) and reused; the headset's browser is told
to trust it once, after checking the SHA-256 fingerprint the runtime prints against the one it shows.
"""

from __future__ import annotations

import datetime
import hashlib
import ipaddress
import os
import shutil
import ssl
import subprocess
import tempfile
from pathlib import Path


class TlsError(RuntimeError):
    pass


def default_dir() -> Path:
    base = os.environ.get("XDG_CONFIG_HOME") or str(Path.home() / ".config")
    return Path(base) / "hoov-edge" / "tls"


def fingerprint(cert_pem: Path) -> str:
    """SHA-256 of the certificate's DER form, as browsers show it (``AB:CD:...``)."""
    der = ssl.PEM_cert_to_DER_cert(cert_pem.read_text())
    h = hashlib.sha256(der).hexdigest().upper()
    return ":".join(h[i : i + 2] for i in range(0, len(h), 2))


def _alt_names(names: list[str]) -> tuple[list[str], list[str]]:
    dns, ips = [], []
    for n in names:
        n = n.strip("[]")
        try:
            ipaddress.ip_address(n)
            ips.append(n)
        except ValueError:
            dns.append(n)
    return dns, ips


def _make_openssl(cert: Path, key: Path, names: list[str], days: int) -> None:
    dns, ips = _alt_names(names)
    san = ",".join([f"DNS:{d}" for d in dns] + [f"IP:{i}" for i in ips])
    cmd = [
        "openssl", "req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes",
        "-keyout", str(key), "-out", str(cert), "-days", str(days), "-subj", "/CN=hoov-edge runtime",
        "-addext", f"subjectAltName={san}",
    ]  # fmt: skip
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        raise TlsError(f"openssl could not make a certificate: {r.stderr.strip()[-300:]}")


def _make_cryptography(cert: Path, key: Path, names: list[str], days: int) -> None:
    try:
        from cryptography import x509
        from cryptography.hazmat.primitives import (
            hashes,
            serialization,
        )
        from cryptography.hazmat.primitives.asymmetric import ec
        from cryptography.x509.oid import NameOID
    except ImportError as exc:
        raise TlsError(
            "no openssl on the PATH and no 'cryptography' package: install one, or pass --tls-cert/--tls-key"
        ) from exc
    dns, ips = _alt_names(names)
    k = ec.generate_private_key(ec.SECP256R1())
    name = x509.Name([x509.NameAttribute(NameOID.COMMON_NAME, "hoov-edge runtime")])
    now = datetime.datetime.now(datetime.timezone.utc)
    san = [x509.DNSName(d) for d in dns] + [x509.IPAddress(ipaddress.ip_address(i)) for i in ips]
    c = (
        x509.CertificateBuilder()
        .subject_name(name)
        .issuer_name(name)
        .public_key(k.public_key())
        .serial_number(x509.random_serial_number())
        .not_valid_before(now - datetime.timedelta(minutes=5))
        .not_valid_after(now + datetime.timedelta(days=days))
        .add_extension(x509.SubjectAlternativeName(san), critical=False)
        .sign(k, hashes.SHA256())
    )
    key.write_bytes(
        k.private_bytes(
            serialization.Encoding.PEM, serialization.PrivateFormat.PKCS8, serialization.NoEncryption()
        )
    )
    cert.write_bytes(c.public_bytes(serialization.Encoding.PEM))


def ensure_certificate(
    names: list[str], directory: Path | None = None, days: int = 825
) -> tuple[Path, Path, bool]:
    """(cert, key, made_now): the stored certificate, or a new self-signed one for ``names`` (host names
    and IP addresses; the subjectAltName). A stored one lacking a name is replaced."""
    d = directory or default_dir()
    cert, key = d / "cert.pem", d / "key.pem"
    names_file = d / "names.txt"
    want = sorted({n.strip("[]") for n in names})
    if cert.is_file() and key.is_file() and names_file.is_file():
        have = set(names_file.read_text().split())
        if set(want) <= have:
            return cert, key, False
        want = sorted(have | set(want))
    d.mkdir(parents=True, exist_ok=True)
    os.chmod(d, 0o700)
    with tempfile.TemporaryDirectory(dir=d) as tmp:
        tc, tk = Path(tmp) / "cert.pem", Path(tmp) / "key.pem"
        if shutil.which("openssl"):
            _make_openssl(tc, tk, want, days)
        else:
            _make_cryptography(tc, tk, want, days)
        os.chmod(tk, 0o600)
        os.replace(tk, key)
        os.replace(tc, cert)
    names_file.write_text("\n".join(want) + "\n")
    return cert, key, True


def server_context(cert: Path, key: Path) -> ssl.SSLContext:
    ctx = ssl.SSLContext(ssl.PROTOCOL_TLS_SERVER)
    ctx.minimum_version = ssl.TLSVersion.TLSv1_2
    try:
        ctx.load_cert_chain(str(cert), str(key))
    except (OSError, ssl.SSLError) as exc:
        raise TlsError(f"cannot load the TLS certificate {cert} / key {key}: {exc}") from exc
    return ctx

"""One content-type rule for every POST under /v1/: a body is JSON, and says so in its Content-Type.

JSON is what FastAPI reads as JSON: `application/json` or `application/*+json`, with any parameters (a charset).
A body sent with another content type, or with none, is answered 415 before anything reads it: on the model routes
and on /v1/jobs alike, from the store or fresh. An empty body needs no content type (`POST /v1/jobs/{id}/cancel`).
"""

from __future__ import annotations

import email.message

JSON_TYPES = "application/json (or application/*+json)"
"""The content types a body may have, as the 415 names them."""


def is_json_content(content_type: str | None) -> bool:
    """What FastAPI parses as JSON: application/json or application/*+json (no content type: not JSON, strict)."""
    if not content_type:
        return False
    message = email.message.Message()
    message["content-type"] = content_type
    subtype = message.get_content_subtype()
    return message.get_content_maintype() == "application" and (
        subtype == "json" or subtype.endswith("+json")
    )


def unsupported_media(content_type: str | None, body: bytes) -> str | None:
    """The 415 detail for `body` sent with `content_type`; None when the rule holds (JSON, or no body at all)."""
    if not body or is_json_content(content_type):
        return None
    given = f"Content-Type {content_type[:80]!r}" if content_type else "no Content-Type"
    return f"a request body must be JSON sent with Content-Type: {JSON_TYPES}; this one came with {given}"

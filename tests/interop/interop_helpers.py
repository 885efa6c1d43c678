"""Shared constants and helpers of the interoperability tests (a module of its own, not
conftest, so that `import` cannot pick up another folder's conftest)."""
import zipfile

MODELS = ["BaseExcitation", "SeriesMount", "Body", "QuarterCarSeries"]


def edited_copy(src, dst, edit, entry="modelDescription.xml"):
    """`dst`: the zip `src` (an FMU) with `entry` replaced by edit(its bytes) -- the
    doctored FMUs that show a check bites."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w") as zout:
        for item in zin.infolist():
            body = zin.read(item)
            zout.writestr(item, edit(body) if item.filename == entry else body)
    return dst

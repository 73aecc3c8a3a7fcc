// Decodes JPEG frames off the main thread: receives {id, blob}, answers {id, bitmap} with the
// ImageBitmap transferred (no copy), or {id, error}.
self.onmessage = async (event) => {
  const { id, blob } = event.data;
  try {
    const bitmap = await createImageBitmap(blob);
    self.postMessage({ id, bitmap }, [bitmap]);
  } catch (err) {
    self.postMessage({ id, error: String(err && err.message || err) });
  }
};

// The footer's room line: the room's name, the link to share with the class, and the token
// field for a protected room.

/**
 * @param {Document} doc  holds #room-name, #share-url and #room-token
 * @param {{room: string, href: string, token: {get(): string, set(v: string)}, onToken: () => void}} o
 *        onToken: the token changed (send it to the server)
 */
export function showRoomFooter(doc, { room, href, token, onToken }) {
  doc.querySelector('#room-name').textContent = room;
  const share = doc.querySelector('#share-url');
  share.textContent = href;
  share.href = href;
  const input = doc.querySelector('#room-token');
  input.value = token.get();
  input.addEventListener('change', () => {
    token.set(input.value);
    onToken();
  });
}

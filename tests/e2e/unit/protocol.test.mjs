// The page's WebSocket message types (web_client/js/messages.js) against the server's, as
// protocol_types prints them from the C++ definitions (server/protocol/message_types.hpp): the
// page switches on no type the server never sends and sends no type the server does not read.
// And no other module of the page spells a message type itself.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFile, readdir } from 'node:fs/promises';

const web = new URL('../../../web_client/js/', import.meta.url);
const { FromServer, ToServer, paramsMessage, authMessage, viewMessage, shaderMessage } = await import(new URL('messages.js', web).href);

const tool = process.env.LITSTREAM_PROTOCOL_TYPES;
const sorted = (list) => [...new Set(list)].sort();

test('the page knows exactly the types the server sends and reads', { skip: !tool && 'LITSTREAM_PROTOCOL_TYPES is not set (ctest sets it)' }, () => {
  const server = JSON.parse(execFileSync(tool, { encoding: 'utf8' }));
  assert.deepEqual(sorted(Object.values(FromServer)), sorted(server.server), 'server → client');
  assert.deepEqual(sorted(Object.values(ToServer)), sorted(server.client), 'client → server');
});

test('each type is named by itself', () => {
  for (const list of [FromServer, ToServer]) {
    for (const [name, type] of Object.entries(list)) assert.equal(name, type);
    assert.ok(Object.isFrozen(list));
  }
});

test('the builders make the messages the server reads, "type" first', () => {
  assert.equal(JSON.stringify(paramsMessage({ material: { shininess: 8 } })), '{"type":"params","patch":{"material":{"shininess":8}}}');
  assert.equal(JSON.stringify(authMessage('s3cret')), '{"type":"auth","token":"s3cret"}');
  assert.equal(JSON.stringify(viewMessage('browser')), '{"type":"view","render":"browser"}');
  assert.equal(JSON.stringify(viewMessage('browser', 'json')), '{"type":"view","render":"browser","format":"json"}');
  assert.equal(JSON.stringify(shaderMessage({ lighting: 'vec3 x;' })), '{"type":"shader","lighting":"vec3 x;"}');
  assert.equal(JSON.stringify(shaderMessage({ deform: null })), '{"type":"shader","deform":null}', 'null: the lecture\'s');
});

async function modules(dir) {
  const out = [];
  for (const entry of await readdir(dir, { withFileTypes: true })) {
    const url = new URL(entry.name + (entry.isDirectory() ? '/' : ''), dir);
    if (entry.isDirectory()) out.push(...await modules(url));
    else if (entry.name.endsWith('.js')) out.push(url);
  }
  return out;
}

test('no other module compares or sets a message type as a string of its own', async () => {
  const types = new Set([...Object.values(FromServer), ...Object.values(ToServer)]);
  const spelled = /\btype\s*(?:===|!==|==|!=|:)\s*['"`]([^'"`]+)['"`]/g;
  const found = [];
  for (const url of await modules(web)) {
    if (url.pathname.endsWith('/js/messages.js')) continue;
    const text = await readFile(url, 'utf8');
    for (const [, name] of text.matchAll(spelled))
      if (types.has(name)) found.push(`${url.pathname.split('/web_client/')[1]}: '${name}'`);
  }
  assert.deepEqual(found, [], 'use FromServer / ToServer (messages.js) instead');
});
